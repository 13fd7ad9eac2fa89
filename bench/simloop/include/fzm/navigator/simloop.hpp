#pragma once
/// @file
/// The navigator driving the simulator core in one process, in lockstep,
/// without DDS: the same step order as fzm-sim's node (begin_step, scan,
/// command, advance), with the scan narrowed to float as on the wire. For
/// the navigation-quality benchmark and figures; the behaviour tests go
/// through the real processes over DDS.

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "fzm/navigator/navigator.hpp"
#include "fzm/sim/simulation.hpp"

namespace fzm::navigator::simloop {

struct RunOptions {
  std::uint64_t step_limit = 0;  ///< 0: the scenario's
  bool record_path = true;
};

struct Sample {
  double t_s, x_m, y_m, heading_rad, speed_mps;
  NavState state;
  double delta_heading_rad, delta_speed_mps, nearest_m, gamma_rad, theta_rad;
  double clearance_m;  ///< ground truth: surface to surface to the nearest body, at this step
  double threat_m =
      std::numeric_limits<double>::infinity();  ///< tracking: the nearest mover's clearance (inf: none)
  bool guarded = false;                         ///< the guard capped this step's speed
  double approach_m =
      std::numeric_limits<double>::infinity();  ///< tracking: the approach cue's clearance (inf: none)
};

struct RobotTrace {
  std::string id;
  std::vector<Sample> path;  ///< one per step, when recorded
  double path_length_m = 0.0;
  std::uint32_t collisions = 0;
  /// Of those: with a moving obstacle; and each collision's class
  /// (collision_class.hpp: at fault, not at fault, unavoidable).
  std::uint32_t collisions_moving = 0;
  std::uint32_t collisions_at_fault = 0;
  std::uint32_t collisions_not_at_fault = 0;
  std::uint32_t collisions_unavoidable = 0;
  /// Each collision: when, with what, its class, and the robot's speed
  /// toward the other body then (m/s, > 0: closing in).
  struct Collision {
    double t_s = 0.0;
    std::string body;
    std::string cls;
    double closing_mps = 0.0;
  };
  std::vector<Collision> collision_log;
  std::uint32_t refused_commands = 0;
  double min_clearance_m = 0.0;  ///< smallest ground-truth clearance seen (surface to surface)
  bool goal_met = false;
  double time_to_goal_s = 0.0;  ///< when the goal was met
  std::uint64_t stuck_steps = 0;
  std::uint64_t escaping_steps = 0;
  /// Steps with a track the tracker calls moving that is more than
  /// kPhantomDistanceM from every moving obstacle's centre (ground truth):
  /// its false movers, what the robot reacts to that is not there.
  std::uint64_t phantom_steps = 0;
  /// Steps with a moving obstacle (its centre) within kNearMoverM of the
  /// robot's centre, and of those the steps where it has a moving track
  /// within kPhantomDistanceM: how much of the motion near it the tracker
  /// sees. (Summed over movers.)
  std::uint64_t mover_near_steps = 0;
  std::uint64_t mover_tracked_steps = 0;
};

inline constexpr double kNearMoverM = 2.0;

/// How far from a moving obstacle's centre a moving track is a phantom: a
/// walker's radius (<= 0.3 m) and the tracker's error while coasting.
inline constexpr double kPhantomDistanceM = 0.8;

struct RunResult {
  sim::EndReason end = sim::EndReason::kError;
  bool goals_met = false;
  std::uint64_t steps = 0;
  double sim_time_s = 0.0;
  std::uint32_t collisions = 0;
  std::vector<RobotTrace> robots;
  /// Each moving obstacle's position at every step (index = step), in the
  /// world file's order: walkers' motion depends on the run, so figures
  /// draw it from here.
  std::vector<std::vector<sim::Vec2>> mover_paths;
};

/// Runs `scenario` with one navigator per robot that has a goal in it.
RunResult run(const sim::Scenario& scenario, const NavigatorParams& params, const ControllerSet& controllers,
              const RunOptions& options = {});

/// Ground-truth clearance of a disc (centre p, radius r) to every body of the
/// model except `self`: distance between surfaces, <= 0 when touching.
double clearance(const sim::WorldModel& model, sim::Vec2 p, double radius_m, const std::string& self);

/// Distance from p to a body's footprint (0 inside).
double distance_to(const sim::Body& body, sim::Vec2 p);

/// Draws the run as a PNG (Fig. 9 style): static obstacles grey, moving
/// ones orange with their scripted paths dashed, the goal's tolerance circle
/// green, the robot's footprint every 2 s and its path (red while escaping).
/// Throws std::runtime_error when the file cannot be written.
void draw_figure(const std::string& file, const sim::Scenario& scenario, const RunResult& result);

/// Ground-truth clearance for an observer outside the simulation (a test
/// watching fzm/mobile/state): the scenario's static bodies as built, its
/// moving obstacles on their scripts at simulated time t. Scripted or
/// requested world changes are not followed (none in the scenarios it is
/// used on).
class ClearanceOracle {
 public:
  explicit ClearanceOracle(sim::Scenario scenario);
  ~ClearanceOracle();
  /// Surface-to-surface clearance of robot `id` centred at p at time t_s;
  /// NaN for an unknown robot.
  double operator()(const std::string& id, sim::Vec2 p, double t_s) const;

 private:
  sim::Scenario scenario_;
  std::unique_ptr<sim::Simulation> built_;
};

}  // namespace fzm::navigator::simloop
