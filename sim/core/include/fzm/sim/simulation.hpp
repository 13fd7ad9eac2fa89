#pragma once
// One running scenario, stepped by whoever owns the clock (the DDS node, a
// test, a benchmark): world model, robots, arms, moving obstacles, scripted
// and requested world changes, collisions, goals and the state hash. Pure
// and deterministic: the same scenario and the same commands give the same
// states, bit for bit.

#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <stop_token>
#include <string>
#include <utility>
#include <vector>

#include "fzm/sim/pedestrians.hpp"
#include "fzm/sim/robots.hpp"
#include "fzm/sim/scenario.hpp"
#include "fzm/sim/world_model.hpp"

namespace fzm::sim {

// How a run ended; the value is fzm-sim's exit status.
enum class EndReason : int {
  kGoalsMet = 0,
  kError = 1,
  kBadConfig = 2,
  kStepLimit = 3,
  kTimeLimit = 4,
  kInterrupted = 5,
  kControllersSilent = 6,
  kCollision = 7,
};
const char* to_string(EndReason reason);

struct CollisionEventData {
  std::uint64_t step = 0;
  std::int64_t stamp_ns = 0;
  std::string body_a;
  std::string body_b;
  Vec2 position;
  double penetration_m = 0.0;
  std::uint32_t total_count = 0;
};

// A safe-stop transition of one robot or arm (docs/sim.md, "Safe stop").
struct SafetyEventData {
  std::uint64_t step = 0;  // the first step whose state shows it
  std::int64_t stamp_ns = 0;
  std::string subject;  // "robot/r1", "arm/adept"
  SafetyTransition transition;
};

struct GoalProgress {
  std::string subject;  // "robot/r1", "arm/adept"
  std::string kind;     // "position", "joints", "mission"
  bool met = false;
  std::uint64_t met_step = 0;
  double distance = 0.0;  // m (robot), rad (arm: max joint error), m to the place (mission; -1 unknown)
  // A mission's MISSION_ARRIVED came with the robot farther than the goal's
  // tolerance from the place: not met (a restarted planner must never make
  // a run pass by saying so; issue 15).
  bool arrival_refused = false;
};

struct RangeScanData {
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  double range_min_m = 0.0;
  double range_max_m = 0.0;
  std::vector<double> ranges_m;  // +inf: no return
};

// The constructor gave up building the OctoMap: `stop` was requested.
class SimulationStopped : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Simulation {
 public:
  // Builds the world model; `stop` cuts the OctoMap's build short (a large
  // world takes seconds) and throws SimulationStopped.
  explicit Simulation(Scenario scenario, std::stop_token stop = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  const Scenario& scenario() const { return scenario_; }
  std::uint64_t step() const { return step_; }
  std::int64_t time_ns() const { return static_cast<std::int64_t>(step_) * dt_ns_; }
  double time_s() const { return static_cast<double>(time_ns()) * 1e-9; }
  std::int64_t dt_ns() const { return dt_ns_; }

  const std::vector<MobileRobot>& robots() const { return robots_; }
  const std::vector<Arm>& arms() const { return arms_; }
  const WorldModel& model() const { return *model_; }
  const std::vector<Gateway>& gateways() const { return gateways_; }
  int robot_index(const std::string& id) const;
  int arm_index(const std::string& id) const;

  // Applies the scenario's scripted changes due at the current step and the
  // requested ones queued since; call before sensing each step. Returns the
  // number of changes applied (errors of requested changes are logged by
  // the caller through `errors`).
  std::size_t begin_step(std::vector<std::string>* errors = nullptr);
  // A change requested while running (the world_command topic): applied at
  // the next begin_step().
  void request_change(WorldChange change) { requested_.push_back(std::move(change)); }
  // Applies one change now; an error message when it cannot be applied.
  std::optional<std::string> apply(const WorldChange& change);
  // Collisions present in the initial state (a scenario starting in contact).
  const std::vector<CollisionEventData>& initial_events() const { return initial_events_; }
  // Bumped whenever the world's bodies or gateways change.
  std::uint64_t world_revision() const { return world_revision_; }
  bool has_moving_obstacles() const { return !scenario_.world.moving_obstacles.empty(); }
  // Each moving obstacle's state now, in the world file's order (scripted
  // ones on their scripts, pedestrians as integrated).
  const std::vector<MoverState>& movers() const { return movers_; }

  // Sensor data of the current step.
  void scan(std::size_t robot, RangeScanData& out) const;
  const std::vector<LinkScan>& proximity(std::size_t arm);

  // Commands for the current step; false when refused (counted by the robot).
  bool command_robot(std::size_t robot, const DriveInput& cmd);
  bool command_arm(std::size_t arm, const JointInput& cmd);

  // Puts a robot somewhere without integrating (scenario tools and tests:
  // e.g. probing which poses are free). Collisions are checked at the next advance().
  void place_robot(std::size_t robot, const Pose2& pose);
  // Sets an arm's joints likewise.
  void place_arm(std::size_t arm, const std::vector<double>& joints_rad);

  // Integrates one step; returns the collision events that began.
  std::vector<CollisionEventData> advance();
  // The safe-stop transitions of the last advance().
  const std::vector<SafetyEventData>& safety_events() const { return safety_events_; }
  // Lockstep: the barrier advanced the current step without this robot's
  // (arm's) command; its driver times the command out at this step. (A
  // controller the barrier awaits has no sim-time timeout: simulated time
  // stands still while the barrier waits.)
  void expire_robot_command(std::size_t robot, std::string reason);
  void expire_arm_command(std::size_t arm, std::string reason);
  // Replaces every robot's and arm's command timeout (fzm-sim --command-timeout).
  void set_command_timeout(double timeout_s);

  // A mission goal reported arrived (by the planner's mission status).
  void mission_arrived(const std::string& robot_id);

  const std::vector<GoalProgress>& goals() const { return goal_progress_; }
  bool all_goals_met() const;
  std::uint32_t collision_count() const { return collision_count_; }
  // The end condition reached at the current step, if any (goals, step
  // limit, time limit, collision when the scenario ends on one).
  std::optional<EndReason> end_reason() const;

  // FNV-1a over every state of the run so far (step 0 to now): robots'
  // poses and speeds, arms' joints, moving obstacles, counters, the commands
  // applied, and whatever the caller folds in (fzm-sim: a digest of every
  // goal, plan, step and mission status and navigation status of the
  // hierarchy, in the lockstep's canonical order).
  std::uint64_t state_hash() const { return hash_; }
  void fold_into_hash(std::uint64_t digest);
  static std::string hex(std::uint64_t h);

 private:
  void hash_state();
  void place_moving_obstacles();
  void walk_pedestrians(double now_s);
  void update_goals();
  std::vector<CollisionEventData> detect_collisions();

  Scenario scenario_;
  std::int64_t dt_ns_;
  double dt_s_;
  std::uint64_t step_ = 0;
  std::unique_ptr<WorldModel> model_;
  std::vector<MobileRobot> robots_;
  std::vector<Arm> arms_;
  std::vector<Gateway> gateways_;
  std::vector<std::string> robot_bodies_;
  std::vector<MoverState> movers_;
  bool has_pedestrians_ = false;
  // What walkers avoid besides each other and the robots (walls, obstacles,
  // closed doors, arm links): the body set changes only with the world's
  // revision, so it is gathered again only then. Scratch of walk_pedestrians.
  std::vector<const Body*> walker_statics_;
  std::optional<std::uint64_t> walker_statics_revision_;
  std::vector<MoverState> walker_next_;
  std::vector<Neighbour> walker_others_;
  std::size_t next_event_ = 0;
  std::vector<WorldChange> requested_;
  std::uint64_t world_revision_ = 0;
  std::vector<std::vector<LinkScan>> link_scans_;
  // (world revision, step) each arm's cached scans were computed at
  std::vector<std::optional<std::pair<std::uint64_t, std::uint64_t>>> link_scans_key_;
  std::set<std::pair<std::string, std::string>> touching_;
  std::uint32_t collision_count_ = 0;
  std::vector<CollisionEventData> initial_events_;
  std::vector<SafetyEventData> safety_events_;
  bool collided_ = false;
  std::vector<GoalProgress> goal_progress_;
  std::set<std::string> missions_arrived_;
  std::uint64_t hash_ = 1469598103934665603ull;
};

}  // namespace fzm::sim
