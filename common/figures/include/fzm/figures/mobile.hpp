#pragma once
/// @file
/// Figures of mobile-robot runs like the chapter's Fig. 9, in world
/// coordinates: walls and static obstacles, gateways (open: green gap,
/// closed: red leaf), moving obstacles as traces, each robot's path coloured
/// by speed with start and goal markers and its footprint at intervals; and,
/// when the run had a plan (Fig. 10), the topological map's sectors and the
/// planned routes. Plain data in, a PNG (or SVG, PDF) out (Cairo); no DDS. Build the scene by hand, from a
/// recording, or from fzm::msg samples (fzm/figures/from_msg.hpp).
///
///   fzm::figures::MobileScene scene;
///   scene.bodies.push_back({fzm::figures::BodyKind::kWall, fzm::figures::box({6, 0}, 12, 0.1)});
///   scene.robots.push_back({.id = "r1", .radius_m = 0.35, .samples = path, .goal = {{10.5, 5}}});
///   fzm::figures::write_png(scene, "run.png");                  // throws FigureError
///   auto view = fzm::figures::viewport(scene, {});               // where a world point lands

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fzm/figures/figure.hpp"

namespace fzm::figures {

enum class BodyKind { kWall, kDoorLeaf, kObstacle };
struct Body {
  BodyKind kind = BodyKind::kObstacle;
  Shape shape;
  std::string id;
};

struct Gateway {
  std::string id;
  Point centre;
  double direction_rad = 0.0;  ///< direction of the wall it sits in
  double width_m = 1.0;
  bool door = true;                             ///< false: an opening (always open)
  bool open = true;                             ///< at the end of the run
  std::optional<std::uint64_t> closed_at_step;  ///< first step it was seen closed after being open
};

/// A moving obstacle: its footprint at the steps it was seen, in step order.
struct MovingTrace {
  std::string id;
  std::vector<std::uint64_t> steps;
  std::vector<Shape> footprints;  ///< one per step
};

/// Where a robot's navigator believed a moving obstacle was (fzm/nav/tracks):
/// a moving, confirmed track at one step.
struct TrackMark {
  std::string robot_id;
  std::uint32_t id = 0;
  std::uint64_t step = 0;
  Point position;
  Point velocity;  ///< m/s, world frame
};

struct PathSample {
  std::uint64_t step = 0;
  Point position;
  double theta_rad = 0.0;  ///< direction of travel
  double speed_mps = 0.0;
};

struct RobotPath {
  std::string id;
  double radius_m = 0.35;
  std::vector<PathSample> samples;  ///< in step order
  std::optional<Point> goal;
  double goal_tolerance_m = 0.0;
};

/// A sector of the topological map (room, corridor, junction), world frame.
struct Sector {
  std::string id;
  std::vector<Point> outline;  ///< in order
};

/// One plan revision of a robot: its steps' targets, in order, world frame.
struct Route {
  std::string robot_id;
  std::uint32_t revision = 0;
  std::vector<Point> targets;
  bool current = true;  ///< false: superseded by a later revision (drawn faded)
};

struct MobileScene {
  std::string title;
  std::string caption;          ///< one line under the title (result, clearance, ...)
  std::vector<Sector> sectors;  ///< drawn under everything else
  std::vector<Route> routes;
  std::vector<Body> bodies;
  std::vector<Gateway> gateways;
  std::vector<MovingTrace> moving;
  std::vector<TrackMark> tracks;  ///< drawn as rings with their velocity (1 s ahead)
  std::vector<RobotPath> robots;
  std::vector<Point> collisions;  ///< where contacts began (red crosses)
};

struct MobileOptions {
  int width_px = 1000;
  int height_px = 800;
  std::size_t footprints = 8;    ///< robot footprints drawn per path, evenly spaced in steps
  std::optional<Bounds> region;  ///< world rectangle shown; default: everything in the scene
  double max_speed_mps = 0.0;    ///< top of the speed colour scale; 0: the fastest sample
};

/// The region a scene shows (options.region, else every sector, body, trace,
/// path, route and goal) and its viewport.
Bounds scene_bounds(const MobileScene& scene);
Viewport viewport(const MobileScene& scene, const MobileOptions& options = {});

/// The speed colour scale: blue (stopped) through green and yellow to red
/// (`max_speed_mps` and above).
Rgb speed_colour(double speed_mps, double max_speed_mps);

/// The indices of the samples drawn with a footprint: `count` evenly spaced
/// in step, first and last included.
std::vector<std::size_t> footprint_indices(const std::vector<PathSample>& samples, std::size_t count);

/// Draws the scene; throws FigureError when it cannot (nothing to draw, an
/// image smaller than 100 × 100, a region of zero size, a file that cannot
/// be written).
void write_png(const MobileScene& scene, const std::filesystem::path& file,
               const MobileOptions& options = {});

/// As write_png, in the format `file`'s extension names (SVG and PDF are
/// vector: the same drawing, `width_px` × `height_px` points).
void write_figure(const MobileScene& scene, const std::filesystem::path& file,
                  const MobileOptions& options = {});

}  // namespace fzm::figures
