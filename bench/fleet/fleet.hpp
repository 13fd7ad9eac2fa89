#pragma once
// fzm-bench-fleet's pieces without processes: the fleet's scenario (N robots
// on a grid in an open hall, each with a goal it cannot reach within the run,
// so that every run lasts exactly its steps), the figures of one run, and
// the table and JSON they print as.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace fzm::bench::fleet {

enum class Deployment {
  kPerRobot,  // one fzm-navigator per robot: --robot rK --lockstep-name navK
  kShared,    // one fzm-navigator serving every robot by key (its default)
};

const char* to_string(Deployment d);
// "per-robot" or "shared"; nullopt otherwise.
std::optional<Deployment> deployment_from(const std::string& name);

// The names the scenario's `lockstep: participants` lists for `robots`
// robots: nav1..navN (per robot) or "navigator" (shared).
std::vector<std::string> participants(Deployment d, int robots);

struct Layout {
  double dt_s = 0.05;
  double max_speed_mps = 0.6;
  double row_spacing_m = 3.0;  // beside each other: each sees its neighbours in its 5 m ring
  // A goal this much further than the robot can go in the run: never met,
  // so the run ends at its step limit.
  double goal_margin_m = 2.0;
  // Between a goal and the start of the next robot of its row.
  double column_gap_m = 3.0;
};

struct Placement {
  std::string id;  // r1..rN
  double x = 0, y = 0, goal_x = 0, goal_y = 0;
};

// Robots on a grid of ceil(sqrt(N)) columns, each heading east to a goal of
// its own row, the next robot of the row a column gap beyond that goal.
std::vector<Placement> place(int robots, std::uint64_t steps, const Layout& layout = {});

// The scenario (docs/sim.md): a hall with walls around the grid, omni
// Robuter III-like robots with a 16-beam ring, lockstep with
// `lockstep: {robots: [r1..rN], participants}`, `end: {step_limit: steps}`.
// `step_timeout_s`: the scenario's clock.step_timeout_s (how long the
// barrier waits for one step's answers).
std::string scenario_yaml(int robots, std::uint64_t steps, Deployment d, double startup_timeout_s,
                          double step_timeout_s, const Layout& layout = {});

// One run's figures. CPU is user + sys of every process of the run.
struct Figures {
  Deployment deployment = Deployment::kShared;
  int robots = 0;
  std::uint64_t steps_requested = 0;
  int processes = 0;
  // From fzm-sim's summary.
  std::string end_reason;
  std::uint64_t steps = 0;
  std::uint64_t lockstep_timeouts = 0;
  std::uint32_t collisions = 0;
  double wall_time_s = 0, startup_wall_s = 0, stepping_wall_s = 0, barrier_wait_s = 0;
  // wait4 of every child: the whole run (start-up and exit included).
  double cpu_s = 0, sim_cpu_s = 0, navigator_cpu_s = 0;
  // The CPU clocks of every child sampled when fzm-sim logs the end of step
  // 0 and again when it logs the end of the run: the steps 1.. alone.
  std::optional<double> stepping_cpu_s;
  bool ok = false;
  std::string failure;  // why not ok

  double steps_per_s() const { return wall_time_s > 0 ? static_cast<double>(steps) / wall_time_s : 0; }
  // Steps 1.. over their wall time (step 0's barrier waits for every process to start).
  double stepping_steps_per_s() const {
    return stepping_wall_s > 0 && steps > 1 ? static_cast<double>(steps - 1) / stepping_wall_s : 0;
  }
  double robot_steps_per_s() const { return stepping_steps_per_s() * robots; }
  double cpu_us_per_robot_step() const {
    return steps > 0 && robots > 0 ? 1e6 * cpu_s / (static_cast<double>(robots) * static_cast<double>(steps))
                                   : 0;
  }
  std::optional<double> stepping_cpu_us_per_robot_step() const {
    if (!stepping_cpu_s || steps < 2 || robots <= 0) return std::nullopt;
    return 1e6 * *stepping_cpu_s / (static_cast<double>(robots) * static_cast<double>(steps - 1));
  }
  double barrier_share() const { return stepping_wall_s > 0 ? barrier_wait_s / stepping_wall_s : 0; }
};

// The Markdown table, one row per run, and its legend.
std::string table(const std::vector<Figures>& runs);
std::string json(const std::vector<Figures>& runs, const std::string& command, const std::string& date);

}  // namespace fzm::bench::fleet
