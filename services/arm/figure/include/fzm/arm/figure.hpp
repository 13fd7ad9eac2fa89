#pragma once
/// @file
/// Figures like the chapter's Fig. 8: the obstacles and the arm drawn at
/// intervals along its motion, as a PNG (Cairo). Plain data in, no DDS: the
/// caller records a run (fzm::arm::RunRecorder does it over DDS) and adds the
/// arm's geometry from the scenario.
///
///   fzm::arm::figure::Scene scene = recorder.scene("adept", geometry);
///   fzm::arm::figure::write_png(scene, "adept_a.png");

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace fzm::arm::figure {

struct Point {
  double x = 0.0;
  double y = 0.0;
};

/// A planar SCARA: base pose (world), link lengths base outwards, joint j's
/// angle relative to link j-1 (CCW), links drawn as capsules.
struct ArmGeometry {
  Point base;
  double base_theta_rad = 0.0;
  std::vector<double> links_m;
  double link_radius_m = 0.03;
};

/// An obstacle's footprint at one step: a circle (radius > 0) or a polygon
/// (world coordinates, in order).
struct Obstacle {
  std::string id;
  std::uint64_t step = 0;  ///< the step this footprint holds from
  bool moving = false;
  Point centre;
  double radius_m = 0.0;
  std::vector<Point> polygon;
};

struct Frame {
  std::uint64_t step = 0;
  std::vector<double> joints_rad;
};

struct Scene {
  std::string title;
  ArmGeometry arm;
  std::vector<Frame> trajectory;    ///< in step order
  std::vector<Obstacle> obstacles;  ///< static ones once; moving ones as snapshots in step order
  std::optional<std::vector<double>> target_rad;
  std::vector<Point> collisions;  ///< where contacts began (drawn as red crosses)
  std::string caption;            ///< one line under the title (result, clearance, ...)
};

struct Options {
  int width_px = 900;
  int height_px = 900;
  std::size_t poses = 14;  ///< arm poses drawn, evenly spaced in steps (start and end included)
};

class FigureError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The joint positions (base, then each link's end) for `joints_rad`.
std::vector<Point> forward_kinematics(const ArmGeometry& arm, const std::vector<double>& joints_rad);

/// The indices of the trajectory frames drawn: `poses` evenly spaced in step,
/// first and last included.
std::vector<std::size_t> pose_indices(const std::vector<Frame>& trajectory, std::size_t poses);

/// Draws the scene; throws FigureError when it cannot (empty trajectory,
/// joints that do not fit the geometry, a file that cannot be written).
void write_png(const Scene& scene, const std::filesystem::path& file, const Options& options = {});

}  // namespace fzm::arm::figure
