#pragma once
/// @file
/// Moving obstacles in the navigator's picture of the world (issue 19): the
/// ring's returns clustered in the world frame, clusters associated with
/// tracks across scans (gated global nearest neighbour), a constant-velocity
/// Kalman filter per track, birth / confirmation / coasting through
/// occlusion / deletion, static vs moving classification, and the nearest
/// obstacle's predicted clearance and time to collision relative to the
/// robot's own velocity.
///
/// Deterministic: no randomness, no clocks (time comes in with the scan);
/// the same inputs give the same tracks and ids. Allocation-free per update
/// once the ring is no larger than TrackerParams::max_beams (buffers are
/// reserved at construction). Not thread-safe: one tracker per robot, used
/// from the navigator's step.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "fzm/navigator/scan.hpp"

namespace fzm::navigator {

/// The tracker's parameters (SI units). Validated by the constructor.
struct TrackerParams {
  double ring_radius_m = 0.35;  ///< sensors' ring around the robot's centre (readings are clearances from it)
  double max_range_m = 4.0;     ///< returns beyond this (clearance) are not clustered
  /// Neighbouring returns (adjacent beams) join one cluster when their points
  /// are closer than this ...
  double cluster_gap_m = 0.35;
  /// ... or than this fraction of the arc between the two beams at their
  /// range (a surface seen at a grazing angle by a sparse ring), whichever is
  /// larger — but never across a jump in range greater than jump_m.
  double cluster_arc_factor = 1.5;
  double jump_m = 0.5;
  /// Clusters wider than this (first to last point) are structure (walls):
  /// never tracked, always static.
  double max_object_extent_m = 1.2;
  /// A cluster is a track candidate only when both neighbouring beams see
  /// past it by at least this (or see nothing): an object standing out
  /// against its background. A sparse ring's single hit on a wall has
  /// neighbours on the same wall and slides along it as the robot moves —
  /// the aperture problem — so it must not become a mover.
  double foreground_margin_m = 0.3;
  /// A cluster of two or more returns whose neighbouring return lies on the
  /// line through its ends (within this) is a piece of a longer surface.
  double line_tolerance_m = 0.1;
  /// Kalman filter: white-acceleration process noise (m/s^2, 1 sigma) and
  /// the measurement's noise along the beam (m, 1 sigma). Across the beam
  /// the noise is at least cross_beam_factor x the arc between beams: the
  /// centroid is quantised to the beams that hit, and the error stays for
  /// several scans (a staircase), so more than the arc / sqrt(12) of a
  /// uniform error.
  double accel_sigma_mps2 = 0.3;
  double range_sigma_m = 0.05;
  double cross_beam_factor = 1.0;
  double initial_speed_sigma_mps = 1.5;  ///< a new track's velocity: unknown, this wide
  /// Association gate: squared Mahalanobis distance (2 dof; 13.8 = 99.9 %)
  /// and a Euclidean cap on the innovation.
  double gate_chi2 = 13.8;
  double gate_max_m = 1.0;
  int confirm_hits = 5;  ///< hits that confirm a tentative track
  /// Deletion: a track that should have been seen (a beam crossed where it
  /// is predicted and saw past it) and was not, this many times in a row;
  /// a tentative one after its first such miss.
  int max_visible_misses = 3;
  /// Coasting: a track hidden (behind a nearer return, between beams, out
  /// of range) is predicted on for at most this long.
  double max_coast_s = 3.0;
  double tentative_coast_s = 0.3;  ///< the same for a track not yet confirmed
  double body_radius_m = 0.15;     ///< how near a beam must pass a track's prediction to have seen it
  /// Moving: confirmed, speed above moving_speed_mps and above
  /// moving_sigmas x its own standard deviation, and its last measured
  /// centroid displaced from where it was born by more than
  /// moving_displacement_m plus a bound on its size: a static object's
  /// returns wander over its surface as the robot moves, and a sparse ring
  /// only bounds its width by the gap to the beams that saw past it (the
  /// cluster's extent + 2 arcs between beams, capped at max_object_extent_m).
  double moving_speed_mps = 0.15;
  double moving_sigmas = 2.0;
  double moving_displacement_m = 0.3;
  /// ... or by more than moving_displacement_m alone when the ring has seen
  /// it leave or enter free space: a beam of this scan passes within
  /// free_space_radius_m of its first return and sees beyond it by
  /// free_space_margin_m (it left), or its nearest return now lies on its
  /// first scan's nearest beam, nearer than that beam's return by the
  /// margin (it came into space that beam saw through). The reference
  /// return is renewed (from the track's cluster) once the ring's centre
  /// has moved from where it was taken by more than free_space_view x the
  /// distance to the return (an angle, radians): rays from (nearly) the
  /// same point through a static body's return hit it again, whatever the
  /// heading, while rays from elsewhere may graze its silhouette and see
  /// past it.
  double free_space_radius_m = 0.03;
  double free_space_margin_m = 0.15;
  double free_space_view = 0.05;
  /// The approach cue (nearest_approaching): a track not (yet) classified
  /// moving — tentative or confirmed — counts as approaching once it has
  /// this many hits, was seen in this scan, and its velocity's component
  /// toward the robot exceeds approach_speed_mps and approach_sigmas x that
  /// component's standard deviation. Static bodies' velocities (the
  /// aperture problem) slide along their surfaces, across the line of
  /// sight, not along it; a walker coming at the robot closes along it.
  /// Only tracks whose clearance from the ring is within approach_range_m
  /// count: farther out a sparse ring hits a body with one beam, whose
  /// return slides over its surface as the ring turns, toward the robot as
  /// well as across (measured: 0.6-1.3 m/s of apparent closing speed on
  /// bodies at rest 2.5-3.6 m away, 16 beams); and a mover that far has
  /// time to be classified moving.
  /// A track with more than approach_max_hits hits that is still not
  /// moving is a body at rest that the ring has long seen (a walker coming
  /// at the robot is classified moving by then, or has met it): its
  /// apparent velocity is the ring's sampling of its surface, not motion.
  /// The track's own history must close too: its last measured centroid
  /// nearer the robot (along the line to the robot's centre now) than its
  /// first by approach_mean_speed_mps x the time since its birth. A sparse
  /// ring's return on the end of a wall — a door's jamb — slides along the
  /// wall as the robot comes nearer, toward the opening and so toward the
  /// robot's line: the filter's velocity says 0.8-1.5 m/s of closing, but
  /// the returns stay on the jamb (drawn run `--row doorway --seed 13`,
  /// docs/navigator.md). A walker coming at the robot has come that far.
  /// 0: not checked (the cue as it was before).
  int approach_hits = 3;
  int approach_max_hits = 40;
  double approach_mean_speed_mps = 0.2;
  double approach_speed_mps = 0.3;
  double approach_sigmas = 2.0;
  double approach_range_m = 2.5;
  /// Time to collision / predicted clearance are looked for this far ahead.
  double horizon_s = 3.0;
  std::size_t max_tracks = 32;
  std::size_t max_beams = 256;  ///< buffers reserved for this many beams
};

/// One tracked obstacle, world frame. Its position is the centroid of its
/// returns (points on its near surface), so its clearance is comparable to
/// the ring's readings. A track that is not moving and was not seen in the
/// last scan is predicted at rest (its velocity forgotten), so that a
/// static body's noisy velocity does not carry its track onto another body.
struct Track {
  std::uint32_t id = 0;  ///< 1, 2, ... in order of birth; never reused
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  /// State (x, y, vx, vy) covariance.
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Identity();
  bool confirmed = false;
  bool moving = false;
  bool updated = false;  ///< associated with a cluster in the last update
  int hits = 0;
  int visible_misses = 0;     ///< consecutive
  double last_seen_s = 0.0;   ///< time of the last associated scan
  double born_s = 0.0;        ///< time of the scan that gave its birth
  double size_bound_m = 0.0;  ///< largest width its clusters allowed (see moving_displacement_m)
  Eigen::Vector2d birth_position = Eigen::Vector2d::Zero();  ///< first measured centroid
  Eigen::Vector2d measured = Eigen::Vector2d::Zero();        ///< last measured centroid
  /// The reference return for free-space evidence: the nearest beam of a
  /// cluster of this track — ring's centre, direction, distance from the
  /// centre to the return.
  Eigen::Vector2d reference_sensor = Eigen::Vector2d::Zero(), reference_direction = Eigen::Vector2d::UnitX();
  double reference_reach_m = 0.0;
  bool free_space_evidence = false;  ///< it was seen to leave or enter free space (latched)
};

/// A cluster of neighbouring returns, world frame.
struct Cluster {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  double range_m = 0.0;                   ///< nearest clearance in the cluster
  double extent_m = 0.0;                  ///< first to last point
  std::size_t first_beam = 0, beams = 0;  ///< beam indices first_beam .. first_beam + beams - 1 (mod ring)
  std::size_t nearest_beam = 0;           ///< the beam of range_m
  bool candidate = false;                 ///< small and in the foreground: may be a tracked object
  std::int32_t track = -1;                ///< index into tracks() after the update, -1: none
};

/// The robot as time to collision sees it: centre and velocity, world frame.
struct RobotMotion {
  double x_m = 0.0, y_m = 0.0;
  double vx_mps = 0.0, vy_mps = 0.0;
  double radius_m = 0.35;  ///< clearance is measured from this circle (the ring)
};

/// What the nearest (soonest) obstacle will do relative to the robot.
struct Threat {
  bool found = false;
  bool moving = false;   ///< a moving track (else a static return or a static track)
  std::uint32_t id = 0;  ///< the track's id; 0 for a return of structure
  double distance_m = std::numeric_limits<double>::infinity();  ///< clearance now
  /// Smallest clearance over [0, horizon] with both moving at constant
  /// velocity (0 when they touch).
  double predicted_distance_m = std::numeric_limits<double>::infinity();
  /// When the clearance first reaches 0 (0 when already touching); +inf when
  /// not within the horizon.
  double time_to_collision_s = std::numeric_limits<double>::infinity();
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
};

/// Clearance and time to collision of one point obstacle at `p` moving at
/// `v` against the robot, looked for over [0, horizon_s]. Pure function.
Threat assess_point(const RobotMotion& robot, const Eigen::Vector2d& p, const Eigen::Vector2d& v,
                    double horizon_s) noexcept;

class Tracker {
 public:
  /// Throws std::invalid_argument naming the field of a parameter out of range.
  explicit Tracker(const TrackerParams& params);

  /// Forgets every track (ids restart at 1).
  void reset() noexcept;

  /// One scan taken at time_s from pose (x, y, heading): predicts the
  /// tracks to time_s, clusters the returns, associates, updates, births,
  /// deletes, classifies. A scan whose time is not after the previous one
  /// predicts nothing (dt = 0). Scans failing check_scan() are ignored.
  void update(const ScanView& scan, double x_m, double y_m, double heading_rad, double time_s) noexcept;

  /// Tracks in order of birth (ids increasing).
  std::span<const Track> tracks() const noexcept { return {tracks_.data(), tracks_.size()}; }
  /// The last update's clusters, in ring order.
  std::span<const Cluster> clusters() const noexcept { return {clusters_.data(), clusters_.size()}; }
  /// Track with this id, or nullptr.
  const Track* find(std::uint32_t id) const noexcept;

  /// The obstacle the robot would meet first: every confirmed moving track
  /// (at its velocity, coasting ones included) and every return of the last
  /// scan not explained by one (at rest), by earliest time to collision
  /// within the horizon, then by smallest predicted clearance.
  Threat nearest_threat(const RobotMotion& robot) const noexcept;
  /// The same over confirmed moving tracks only.
  Threat nearest_moving(const RobotMotion& robot) const noexcept;
  /// The approach cue: the soonest of the tracks that close on the robot
  /// before they are classified moving (see TrackerParams::approach_hits),
  /// at their velocity; found false when none. Its `moving` is false.
  Threat nearest_approaching(const RobotMotion& robot) const noexcept;

  /// Births refused because max_tracks were alive (diagnostics).
  std::uint64_t refused_births() const noexcept { return refused_; }
  const TrackerParams& params() const noexcept { return params_; }

 private:
  struct Point {
    Eigen::Vector2d p;
    Eigen::Vector2d u;  // the beam's direction, world frame
    double range;
    double angle;  // world frame
    bool valid;    // finite return within max_range_m
  };
  struct Pair {
    double cost;
    std::uint32_t track, cluster;
  };
  void cluster_scan(const ScanView& scan, double x_m, double y_m, double heading_rad) noexcept;
  void predict(double dt) noexcept;
  void associate() noexcept;
  void correct(Track& t, const Cluster& c) noexcept;
  void handle_misses(const ScanView& scan, double time_s) noexcept;
  void birth(double time_s) noexcept;
  void classify() noexcept;
  bool free_space_evidence(const Track& t, const Cluster* c) const noexcept;
  void set_reference(Track& t, const Cluster& c) const noexcept;
  Eigen::Matrix2d measurement_noise(const Cluster& c) const noexcept;
  double size_bound(const Cluster& c) const noexcept;

  TrackerParams params_;
  std::vector<Track> tracks_;
  std::vector<Cluster> clusters_;
  std::vector<Point> points_;
  std::vector<Pair> pairs_;
  std::vector<unsigned char> point_used_;             // return explained by a moving track's cluster
  Eigen::Vector2d sensor_ = Eigen::Vector2d::Zero();  // robot centre at the last scan
  double angle_increment_ = 0.0;
  double last_time_s_ = 0.0;
  bool have_time_ = false;
  std::uint32_t next_id_ = 1;
  std::uint64_t refused_ = 0;
};

}  // namespace fzm::navigator
