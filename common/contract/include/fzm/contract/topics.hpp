#pragma once
/// @file
/// The topic catalogue: every topic of the system, its IDL type, QoS, rate
/// and the processes on each side, in one place. No service spells a topic
/// name by hand; docs/topics.md is generated from this table (`fzm contracts
/// --markdown`) and a test keeps the two equal.
///
/// Plain data, no DDS: code that only needs names (figures, the logger's
/// plots, orchestration) includes this. fzm/dds/topics.hpp binds each entry
/// to its generated type (fzm::dds::Topic<T>) for readers and writers.

#include <array>
#include <span>
#include <string_view>

#include "fzm/contract/qos.hpp"

namespace fzm::contract {

// What the docs say about a topic; `type_name` and `keyed` are checked
// against the generated type support by a unit test (tests/dds).
struct TopicSpec {
  std::string_view name;
  std::string_view type_name;
  std::string_view idl_file;
  bool keyed;
  QosSpec qos;
  std::string_view rate;
  std::string_view publishers;
  std::string_view subscribers;
};

namespace topics {

// One entry per topic, laid out by hand like the docs table.
// clang-format off
inline constexpr TopicSpec kClock{"fzm/sim/clock", "fzm::msg::Clock", "sim", false,
    qos::kLatched, "once per step", "fzm-sim", "fzm-arm, fzm-navigator, fzm-planner, fzm-logger"};
inline constexpr TopicSpec kStepAck{"fzm/sim/step_ack", "fzm::msg::StepAck", "sim", true,
    qos::kCommand, "once per step per lockstep participant", "fzm-planner, fzm-navigator (lockstep participants)",
    "fzm-sim, fzm-logger"};
inline constexpr TopicSpec kWorld{"fzm/sim/world", "fzm::msg::WorldObstacles", "sim",
    false, qos::kLatched, "on change, and every 10 steps while obstacles move", "fzm-sim",
    "fzm-planner, fzm-logger, figures"};
inline constexpr TopicSpec kWorldCommand{"fzm/sim/world_command", "fzm::msg::WorldCommand",
    "sim", false, qos::kRequest, "on demand", "tests, fzm-planner experiments, scenario scripts",
    "fzm-sim"};
inline constexpr TopicSpec kCollision{"fzm/sim/collision", "fzm::msg::CollisionEvent",
    "sim", false, qos::kEvent, "on each new contact", "fzm-sim", "tests, fzm-logger"};
inline constexpr TopicSpec kRobotDescription{"fzm/sim/robot_description", "fzm::msg::RobotDescription",
    "description", true, qos::kLatched, "once at start-up per robot and arm", "fzm-sim",
    "fzm-navigator (sensor ring), fzm-arm (joint limits), fzm-logger, figures (fzm plot, fzm run --figure)"};

inline constexpr TopicSpec kMobileState{"fzm/mobile/state", "fzm::msg::MobileState", "mobile",
    true, qos::kStream, "once per step per robot", "fzm-sim", "fzm-navigator, fzm-planner, fzm-logger"};
inline constexpr TopicSpec kRangeScan{"fzm/mobile/scan", "fzm::msg::RangeScan", "mobile", true,
    qos::kStream, "once per step per robot", "fzm-sim", "fzm-navigator, fzm-logger"};
inline constexpr TopicSpec kDriveCommand{"fzm/mobile/drive_cmd", "fzm::msg::DriveCommand",
    "mobile", true, qos::kCommand, "once per step per robot", "fzm-navigator", "fzm-sim, fzm-logger"};
inline constexpr TopicSpec kLocalGoal{"fzm/nav/local_goal", "fzm::msg::LocalGoal", "mobile", true,
    qos::kLatched, "on change", "fzm-planner (geometric level), fzm-sim (scenario goals)",
    "fzm-navigator, fzm-logger"};
inline constexpr TopicSpec kNavStatus{"fzm/nav/status", "fzm::msg::NavigationStatus",
    "mobile", true, qos::kStatus, "once per step per robot", "fzm-navigator",
    "fzm-planner, fzm-sim (goal check), fzm-logger"};
inline constexpr TopicSpec kTracks{"fzm/nav/tracks", "fzm::msg::TrackedObstacles",
    "mobile", true, qos::kStream, "once per step per robot, while tracking is on", "fzm-navigator",
    "fzm-planner (geometric level), fzm-logger, tests"};

inline constexpr TopicSpec kArmState{"fzm/arm/state", "fzm::msg::ArmState", "arm", true,
    qos::kStream, "once per step per arm", "fzm-sim", "fzm-arm, fzm-logger"};
inline constexpr TopicSpec kLinkProximity{"fzm/arm/proximity", "fzm::msg::LinkProximity",
    "arm", true, qos::kStream, "once per step per arm", "fzm-sim", "fzm-arm, fzm-logger"};
inline constexpr TopicSpec kArmTarget{"fzm/arm/target", "fzm::msg::ArmTarget", "arm", true,
    qos::kLatched, "on change", "fzm-sim (scenario targets), users", "fzm-arm, fzm-logger"};
inline constexpr TopicSpec kJointCommand{"fzm/arm/joint_cmd", "fzm::msg::JointCommand", "arm",
    true, qos::kCommand, "once per step per arm", "fzm-arm", "fzm-sim, fzm-logger"};
inline constexpr TopicSpec kArmStatus{"fzm/arm/status", "fzm::msg::ArmStatus", "arm", true,
    qos::kStream, "once per step per arm", "fzm-arm", "fzm-sim (goal check), fzm-logger"};

inline constexpr TopicSpec kNavRequest{"fzm/mission/request", "fzm::msg::NavigationRequest",
    "mission", true, qos::kRequest, "on demand", "fzm goal, fzm-sim (scenario missions), tests",
    "fzm-planner, fzm-logger"};
inline constexpr TopicSpec kPlan{"fzm/mission/plan", "fzm::msg::Plan", "mission", true, qos::kLatched,
    "per request and replan", "fzm-planner (topological level)",
    "fzm-planner (geometric level), fzm goal, fzm-logger"};
inline constexpr TopicSpec kStepStatus{"fzm/mission/step_status", "fzm::msg::StepStatus",
    "mission", true, qos::kEvent, "on step change", "fzm-planner (geometric level)",
    "fzm-planner (topological level), fzm-logger"};
inline constexpr TopicSpec kMissionStatus{"fzm/mission/status", "fzm::msg::MissionStatus",
    "mission", true, qos::kLatched, "on change", "fzm-planner (topological level)",
    "fzm goal, fzm-sim (goal check), fzm-logger"};
inline constexpr TopicSpec kTopologicalMap{"fzm/map/topological", "fzm::msg::TopologicalMap",
    "mission", false, qos::kLatched, "once at start and on change", "fzm-planner (topological level)",
    "fzm-logger, figures"};

inline constexpr TopicSpec kHeartbeat{"fzm/system/heartbeat", "fzm::msg::Heartbeat", "system", true,
    qos::kHeartbeat, "2 Hz per process", "every fzm process", "fzm launch, fzm status, fzm-logger"};
inline constexpr TopicSpec kPing{"fzm/bench/ping", "fzm::msg::PingSample", "system", false,
    qos::kBench, "as fast as answered", "fzm-bench-latency (ping side)", "fzm-bench-latency (pong side)"};
inline constexpr TopicSpec kPong{"fzm/bench/pong", "fzm::msg::PingSample", "system", false,
    qos::kBench, "as fast as answered", "fzm-bench-latency (pong side)", "fzm-bench-latency (ping side)"};

inline constexpr TopicSpec kLoggerStatus{"fzm/logger/status", "fzm::msg::LoggerStatus", "system", true,
    qos::kLatched, "1 Hz per recording logger, and when it becomes ready",
    "fzm-logger, fzm record, fzm-foxglove (--ready-when-clients)",
    "fzm status, tests, fzm-logger, fzm-sim (--await-logger)"};
inline constexpr TopicSpec kSafetyEvent{"fzm/system/safety_event", "fzm::msg::SafetyEvent", "system", true,
    qos::kEvent, "on each safe-stop transition", "fzm-sim (command timeouts), fzm-navigator, fzm-arm (simulator silent)",
    "tests, fzm-logger"};
// clang-format on

// Every topic, in catalogue order (the order of docs/topics.md). The DDS
// binding's for_each_topic() is checked at compile time to run in this order.
inline constexpr std::array<const TopicSpec*, 27> kAll{
    &kClock,       &kStepAck,       &kWorld,         &kWorldCommand,   &kCollision, &kRobotDescription,
    &kMobileState, &kRangeScan,     &kDriveCommand,  &kLocalGoal,      &kNavStatus, &kTracks,
    &kArmState,    &kLinkProximity, &kArmTarget,     &kJointCommand,   &kArmStatus, &kNavRequest,
    &kPlan,        &kStepStatus,    &kMissionStatus, &kTopologicalMap, &kHeartbeat, &kPing,
    &kPong,        &kLoggerStatus,  &kSafetyEvent};

}  // namespace topics
}  // namespace fzm::contract
