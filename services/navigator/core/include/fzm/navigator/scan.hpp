#pragma once
/// @file
/// Scan reduction: the nearest obstacle inside the scan cylinder around the
/// platform (chapter §4.1), from a ring of range sensors.

#include <cstddef>
#include <limits>
#include <span>

namespace fzm::navigator {

/// A ring of range readings in the robot frame (angle 0 = direction of
/// travel, CCW positive), as fzm::msg::RangeScan carries them. Ranges are
/// measured from the sensor ring, i.e. they are clearances from the
/// platform's surface when the ring sits on the footprint (the simulator's
/// default). Non-owning.
struct ScanView {
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  double range_min_m = 0.0;
  double range_max_m = 0.0;
  std::span<const float> ranges_m;  ///< +inf: no return within range_max_m; NaN: no reading

  /// Beam i's direction, unwrapped: in the robot's frame, or in the world's
  /// given the robot's heading (added first, as every caller did before, so
  /// the results are the same to the bit).
  double beam_angle_rad(std::size_t i, double heading_rad = 0.0) const noexcept {
    return heading_rad + angle_min_rad + static_cast<double>(i) * angle_increment_rad;
  }
};

/// The nearest obstacle, or "none" (the chapter's "far").
struct NearestObstacle {
  bool detected = false;
  double distance_m = std::numeric_limits<double>::infinity();  ///< clearance, m
  double angle_rad = 0.0;  ///< gamma: robot frame, CCW positive, wrapped to (-pi, pi]
  std::size_t beam = 0;    ///< index of the beam, when detected
};

/// A reading as the reduction uses it: NaN stays NaN (skipped), a finite
/// value below range_min_m becomes range_min_m, +inf stays +inf.
inline double usable_range(float raw, double range_min_m) noexcept {
  const double r = static_cast<double>(raw);
  return r < range_min_m ? range_min_m : r;  // NaN compares false and passes through
}

/// Why a scan cannot be used this step.
enum class ScanProblem { kNone, kEmpty, kBadGeometry };

/// The nearest reading r <= radius_m. Readings that are NaN are skipped;
/// +inf means nothing in range. A finite reading below range_min_m (a
/// contact the sensor cannot resolve) counts as range_min_m: conservative.
/// Allocation-free; O(beams).
NearestObstacle nearest_obstacle(const ScanView& scan, double radius_m) noexcept;

/// kEmpty when there are no beams, kBadGeometry when the angles or limits
/// are not finite or increment is <= 0 with more than one beam.
ScanProblem check_scan(const ScanView& scan) noexcept;

/// Smallest reading (with the same rules) among beams whose angle is within
/// half_width_rad of direction_rad (robot frame); +inf when none. Used by the
/// behaviours to ask "is that direction free?".
double min_range_in_sector(const ScanView& scan, double direction_rad, double half_width_rad) noexcept;

/// The robot's footprint and how the ring's readings are joined into
/// obstacles, for free_run().
struct FreeRunGeometry {
  double ring_radius_m =
      0.35;  ///< the sensor ring around the robot's centre (readings are clearances from it)
  double half_width_m = 0.45;  ///< a disc of this radius around the centre must not touch a reading
  /// Two returns of neighbouring beams closer together than this are joined
  /// by a segment: the robot could not pass between them anyway, and a
  /// sparse ring (16 beams, 22.5 deg) leaves long unseen stretches of a wall.
  double join_m = 0.9;
};

/// How far the robot can travel straight along `direction_rad` (robot
/// frame) before a disc of geometry.half_width_m around its centre touches a
/// reading (or a joined segment), capped at max_m; 0 when one is already
/// inside that disc ahead of the centre. Readings behind the centre (with
/// respect to the direction) are ignored: moving away from them is free.
/// Allocation-free, O(beams).
double free_run(const ScanView& scan, const FreeRunGeometry& geometry, double direction_rad,
                double max_m) noexcept;

}  // namespace fzm::navigator
