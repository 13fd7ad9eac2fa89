#pragma once
// A scenario: a world, the clock, the end conditions, the goals the sim
// publishes as scenario director, the controllers lockstep waits for, the
// processes `fzm run` starts, and scripted changes of the world.

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "fzm/sim/world.hpp"

namespace fzm::sim {

enum class ClockMode { kLockstep, kRealtime };

// The lockstep step timeout when the scenario names participants and sets none.
inline constexpr double kParticipantStepTimeout_s = 10.0;

struct ClockSpec {
  double dt_s = 0.05;
  ClockMode mode = ClockMode::kLockstep;
  double step_timeout_s = 2.0;        // lockstep: wait this long for a step's commands (see below)
  int max_consecutive_timeouts = 25;  // lockstep: then give up (exit status 6)
  double startup_timeout_s = 20.0;    // lockstep: wait this long for controllers to appear
  double realtime_factor = 1.0;       // realtime: sim seconds per wall second
};

struct EndSpec {
  std::uint64_t step_limit = 10000;
  double time_limit_s = 0.0;  // 0: none
  bool end_on_collision = false;
};

// A process `fzm run` starts: a logical name ("navigator", "arm", "planner",
// "test-controller") resolved to a binary (docs/sim.md), with arguments.
struct ProcessRef {
  std::string name;
  std::vector<std::string> args;
};

// Goals. A robot goal is published as a LocalGoal on fzm/nav/local_goal; an
// arm goal as an ArmTarget on fzm/arm/target; a mission goal as a
// NavigationRequest on fzm/mission/request.
struct RobotGoal {
  std::string robot_id;
  Vec2 position;
  double tolerance_m = 0.3;
  double max_speed_mps = 0.5;
  bool stop_at_goal = true;
};
struct ArmGoal {
  std::string arm_id;
  std::vector<double> joints_rad;
  double tolerance_rad = 0.035;
};
struct MissionGoal {
  std::string robot_id;
  std::string place;         // "R2/desk", "C1", ...
  double tolerance_m = 0.5;  // ground-truth check against the world's place, when it is one
};
using Goal = std::variant<RobotGoal, ArmGoal, MissionGoal>;

// Changes of the world, from the scenario's script or the world_command topic.
struct OpenGateway {
  std::string id;
};
struct CloseGateway {
  std::string id;
};
struct AddObstacle {
  Obstacle obstacle;
};
struct MoveObstacle {
  std::string id;
  Pose2 pose;
};
struct RemoveObstacle {
  std::string id;
};
using WorldChange = std::variant<OpenGateway, CloseGateway, AddObstacle, MoveObstacle, RemoveObstacle>;

struct ScriptedChange {
  std::uint64_t at_step = 0;  // applied before this step's sensor data
  WorldChange change;
};

struct Scenario {
  std::string name;
  std::string description;
  std::string source;  // file it came from
  World world;
  ClockSpec clock;
  EndSpec end;
  std::vector<ProcessRef> processes;
  std::vector<std::string> wait_robots;        // lockstep: a DriveCommand per robot per step
  std::vector<std::string> wait_arms;          // lockstep: a JointCommand per arm per step
  std::vector<std::string> wait_participants;  // lockstep: a StepAck per participant per step
  std::vector<Goal> goals;
  std::vector<ScriptedChange> events;  // sorted by step
};

}  // namespace fzm::sim
