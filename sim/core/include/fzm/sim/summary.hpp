#pragma once
// The summary of one run: what `fzm-sim --summary FILE` writes (one JSON
// object) and `fzm run` prints.

#include <cstdint>
#include <string>
#include <vector>

#include "fzm/sim/simulation.hpp"

namespace fzm::sim {

struct RobotSummary {
  std::string id;
  double path_length_m = 0.0;
  std::uint32_t collisions = 0;
  std::uint32_t refused_commands = 0;
  Pose2 final_pose;
};

struct ArmSummary {
  std::string id;
  std::uint32_t collisions = 0;
  std::uint32_t refused_commands = 0;
  std::vector<double> final_joints_rad;
};

struct Summary {
  std::string scenario;
  std::string mode;  // "lockstep" or "realtime"
  EndReason end = EndReason::kError;
  bool goals_met = false;
  std::vector<GoalProgress> goals;
  std::uint32_t collisions = 0;
  std::uint64_t steps = 0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  std::uint64_t lockstep_timeouts = 0;
  // Steps at whose end every controller the scenario awaits (`lockstep:
  // {robots, arms}`) had answered them (Lockstep::controllers_answered): in
  // real time, the steps answered within their step; the clock owner's.
  std::uint64_t steps_answered = 0;
  // The first of them (`steps` when none): before it the controllers were
  // still starting (in real time fzm-sim does not wait for their first answer).
  std::uint64_t first_answered_step = 0;
  // Where the clock owner's wall time went (lockstep; never hashed, never
  // compared): `startup_wall_s` from the start of the run to the end of step
  // 0's barrier (discovery, the wait for the controllers, their first
  // answers); `stepping_wall_s` from there to the end of the last step; and
  // `barrier_wait_s`, the part of the latter spent in the lockstep barrier
  // waiting for the steps' answers (steps 1.., so a step's barrier share is
  // barrier_wait_s / stepping_wall_s). Real time: the barrier is 0.
  double startup_wall_s = 0.0;
  double stepping_wall_s = 0.0;
  double barrier_wait_s = 0.0;
  std::uint64_t refused_commands = 0;
  std::vector<RobotSummary> robots;
  std::vector<ArmSummary> arms;
  std::string state_hash;  // 16 hex digits
};

// The simulation's part of the summary (wall time and timeouts are the clock owner's).
Summary summarize(const Simulation& sim, EndReason end);
std::string to_json(const Summary& summary);
// Throws std::runtime_error when `json` is not a summary.
Summary summary_from_json(const std::string& json);
// A few human-readable lines.
std::string to_text(const Summary& summary);

}  // namespace fzm::sim
