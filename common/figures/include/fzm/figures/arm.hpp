#pragma once
/// @file
/// Figures like the chapter's Fig. 8: the obstacles and the arm drawn at
/// intervals along its motion, as a PNG. Plain data in, no DDS: the caller
/// records a run (`fzm plot` from a recording, fzm::arm::RunRecorder over
/// DDS) and takes the arm's geometry from its robot description
/// (fzm/sim/robot_description; from_msg.hpp: arm_geometry()).
///
///   fzm::figures::ArmScene scene = recorder.scene("adept", geometry, "adept_a");
///   fzm::figures::write_png(scene, "adept_a.png");              // throws FigureError

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fzm/figures/figure.hpp"

namespace fzm::figures {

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
struct ArmObstacle {
  std::string id;
  std::uint64_t step = 0;  ///< the step this footprint holds from
  bool moving = false;
  Point centre;
  double radius_m = 0.0;
  std::vector<Point> polygon;
};

struct ArmFrame {
  std::uint64_t step = 0;
  std::vector<double> joints_rad;
};

struct ArmScene {
  std::string title;
  ArmGeometry arm;
  std::vector<ArmFrame> trajectory;    ///< in step order
  std::vector<ArmObstacle> obstacles;  ///< static ones once; moving ones as snapshots in step order
  std::optional<std::vector<double>> target_rad;
  std::vector<Point> collisions;  ///< where contacts began (drawn as red crosses)
  std::string caption;            ///< one line under the title (result, clearance, ...)
};

struct ArmOptions {
  int width_px = 900;
  int height_px = 900;
  std::size_t poses = 14;  ///< arm poses drawn, evenly spaced in steps (start and end included)
};

/// The joint positions (base, then each link's end) for `joints_rad`.
std::vector<Point> forward_kinematics(const ArmGeometry& arm, const std::vector<double>& joints_rad);

/// The indices of the trajectory frames drawn: `poses` evenly spaced in step,
/// first and last included.
std::vector<std::size_t> pose_indices(const std::vector<ArmFrame>& trajectory, std::size_t poses);

/// Draws the scene; throws FigureError when it cannot (empty trajectory,
/// joints that do not fit the geometry, a file that cannot be written).
void write_png(const ArmScene& scene, const std::filesystem::path& file, const ArmOptions& options = {});

}  // namespace fzm::figures
