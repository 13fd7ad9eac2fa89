#pragma once
// The topic catalogue: every topic of the system, its IDL type, QoS, rate and
// the processes on each side, in one place. No service spells a topic name
// by hand; docs/topics.md is generated from this table (`fzm topics --markdown`)
// and a test keeps the two equal.

#include <string_view>

#include "fzm/dds/qos.hpp"
#include "fzm/msg/armPubSubTypes.h"
#include "fzm/msg/descriptionPubSubTypes.h"
#include "fzm/msg/missionPubSubTypes.h"
#include "fzm/msg/mobilePubSubTypes.h"
#include "fzm/msg/simPubSubTypes.h"
#include "fzm/msg/systemPubSubTypes.h"

namespace fzm::dds {

// Maps a generated data type to its generated type support.
template <class T>
struct PubSubTypeOf;

#define FZM_DDS_TYPE(NAME)                        \
  template <>                                     \
  struct PubSubTypeOf<::fzm::msg::NAME> {         \
    using type = ::fzm::msg::NAME##PubSubType;    \
  }

FZM_DDS_TYPE(Clock);
FZM_DDS_TYPE(WorldObstacles);
FZM_DDS_TYPE(WorldCommand);
FZM_DDS_TYPE(CollisionEvent);
FZM_DDS_TYPE(RobotDescription);
FZM_DDS_TYPE(MobileState);
FZM_DDS_TYPE(RangeScan);
FZM_DDS_TYPE(DriveCommand);
FZM_DDS_TYPE(LocalGoal);
FZM_DDS_TYPE(NavigationStatus);
FZM_DDS_TYPE(ArmState);
FZM_DDS_TYPE(LinkProximity);
FZM_DDS_TYPE(ArmTarget);
FZM_DDS_TYPE(JointCommand);
FZM_DDS_TYPE(ArmStatus);
FZM_DDS_TYPE(NavigationRequest);
FZM_DDS_TYPE(Plan);
FZM_DDS_TYPE(StepStatus);
FZM_DDS_TYPE(MissionStatus);
FZM_DDS_TYPE(TopologicalMap);
FZM_DDS_TYPE(Heartbeat);
FZM_DDS_TYPE(PingSample);
FZM_DDS_TYPE(LoggerStatus);
#undef FZM_DDS_TYPE

// What the docs say about a topic; `type_name` and `keyed` are checked
// against the generated type support by a unit test.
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

template <class T>
struct Topic {
  using Type = T;
  using PubSubType = typename PubSubTypeOf<T>::type;
  TopicSpec spec;
};

namespace topics {
using namespace ::fzm::msg;

inline constexpr Topic<Clock> kClock{{"fzm/sim/clock", "fzm::msg::Clock", "sim", false,
    qos::kLatched, "once per step", "fzm-sim", "fzm-arm, fzm-navigator, fzm-planner, fzm-logger"}};
inline constexpr Topic<WorldObstacles> kWorld{{"fzm/sim/world", "fzm::msg::WorldObstacles", "sim",
    false, qos::kLatched, "on change, and every 10 steps while obstacles move", "fzm-sim",
    "fzm-planner, fzm-logger, figures"}};
inline constexpr Topic<WorldCommand> kWorldCommand{{"fzm/sim/world_command", "fzm::msg::WorldCommand",
    "sim", false, qos::kRequest, "on demand", "tests, fzm-planner experiments, scenario scripts",
    "fzm-sim"}};
inline constexpr Topic<CollisionEvent> kCollision{{"fzm/sim/collision", "fzm::msg::CollisionEvent",
    "sim", false, qos::kEvent, "on each new contact", "fzm-sim", "tests, fzm-logger"}};
inline constexpr Topic<RobotDescription> kRobotDescription{{"fzm/sim/robot_description",
    "fzm::msg::RobotDescription", "description", true, qos::kLatched, "once at start-up per robot and arm",
    "fzm-sim", "fzm-logger, figures (fzm plot, fzm run --figure)"}};

inline constexpr Topic<MobileState> kMobileState{{"fzm/mobile/state", "fzm::msg::MobileState", "mobile",
    true, qos::kStream, "once per step per robot", "fzm-sim", "fzm-navigator, fzm-planner, fzm-logger"}};
inline constexpr Topic<RangeScan> kRangeScan{{"fzm/mobile/scan", "fzm::msg::RangeScan", "mobile", true,
    qos::kStream, "once per step per robot", "fzm-sim", "fzm-navigator, fzm-logger"}};
inline constexpr Topic<DriveCommand> kDriveCommand{{"fzm/mobile/drive_cmd", "fzm::msg::DriveCommand",
    "mobile", true, qos::kCommand, "once per step per robot", "fzm-navigator", "fzm-sim, fzm-logger"}};
inline constexpr Topic<LocalGoal> kLocalGoal{{"fzm/nav/local_goal", "fzm::msg::LocalGoal", "mobile", true,
    qos::kLatched, "on change", "fzm-planner (geometric level), fzm-sim (scenario goals)",
    "fzm-navigator, fzm-logger"}};
inline constexpr Topic<NavigationStatus> kNavStatus{{"fzm/nav/status", "fzm::msg::NavigationStatus",
    "mobile", true, qos::kStream, "once per step per robot", "fzm-navigator",
    "fzm-planner, fzm-sim (goal check), fzm-logger"}};

inline constexpr Topic<ArmState> kArmState{{"fzm/arm/state", "fzm::msg::ArmState", "arm", true,
    qos::kStream, "once per step per arm", "fzm-sim", "fzm-arm, fzm-logger"}};
inline constexpr Topic<LinkProximity> kLinkProximity{{"fzm/arm/proximity", "fzm::msg::LinkProximity",
    "arm", true, qos::kStream, "once per step per arm", "fzm-sim", "fzm-arm, fzm-logger"}};
inline constexpr Topic<ArmTarget> kArmTarget{{"fzm/arm/target", "fzm::msg::ArmTarget", "arm", true,
    qos::kLatched, "on change", "fzm-sim (scenario targets), users", "fzm-arm, fzm-logger"}};
inline constexpr Topic<JointCommand> kJointCommand{{"fzm/arm/joint_cmd", "fzm::msg::JointCommand", "arm",
    true, qos::kCommand, "once per step per arm", "fzm-arm", "fzm-sim, fzm-logger"}};
inline constexpr Topic<ArmStatus> kArmStatus{{"fzm/arm/status", "fzm::msg::ArmStatus", "arm", true,
    qos::kStream, "once per step per arm", "fzm-arm", "fzm-sim (goal check), fzm-logger"}};

inline constexpr Topic<NavigationRequest> kNavRequest{{"fzm/mission/request", "fzm::msg::NavigationRequest",
    "mission", true, qos::kRequest, "on demand", "fzm goal, fzm-sim (scenario missions), tests",
    "fzm-planner, fzm-logger"}};
inline constexpr Topic<Plan> kPlan{{"fzm/mission/plan", "fzm::msg::Plan", "mission", true, qos::kLatched,
    "per request and replan", "fzm-planner (topological level)",
    "fzm-planner (geometric level), fzm goal, fzm-logger"}};
inline constexpr Topic<StepStatus> kStepStatus{{"fzm/mission/step_status", "fzm::msg::StepStatus",
    "mission", true, qos::kEvent, "on step change", "fzm-planner (geometric level)",
    "fzm-planner (topological level), fzm-logger"}};
inline constexpr Topic<MissionStatus> kMissionStatus{{"fzm/mission/status", "fzm::msg::MissionStatus",
    "mission", true, qos::kLatched, "on change", "fzm-planner (topological level)",
    "fzm goal, fzm-sim (goal check), fzm-logger"}};
inline constexpr Topic<TopologicalMap> kTopologicalMap{{"fzm/map/topological", "fzm::msg::TopologicalMap",
    "mission", false, qos::kLatched, "once at start and on change", "fzm-planner (topological level)",
    "fzm-logger, figures"}};

inline constexpr Topic<Heartbeat> kHeartbeat{{"fzm/system/heartbeat", "fzm::msg::Heartbeat", "system", true,
    qos::kHeartbeat, "2 Hz per process", "every fzm process", "fzm launch, fzm status, fzm-logger"}};
inline constexpr Topic<PingSample> kPing{{"fzm/bench/ping", "fzm::msg::PingSample", "system", false,
    qos::kBench, "as fast as answered", "fzm-bench-latency (ping side)", "fzm-bench-latency (pong side)"}};
inline constexpr Topic<PingSample> kPong{{"fzm/bench/pong", "fzm::msg::PingSample", "system", false,
    qos::kBench, "as fast as answered", "fzm-bench-latency (pong side)", "fzm-bench-latency (ping side)"}};

inline constexpr Topic<LoggerStatus> kLoggerStatus{{"fzm/logger/status", "fzm::msg::LoggerStatus", "system", true,
    qos::kLatched, "1 Hz per recording logger, and when it becomes ready", "fzm-logger, fzm record",
    "fzm status, tests, fzm-logger, fzm-sim (--await-logger)"}};

// Calls f(topic) for every topic of the catalogue, with its static type, so
// tools that handle all topics (logger, `fzm topics`, docs) cannot drift.
template <class F>
void for_each_topic(F&& f) {
  f(kClock);
  f(kWorld);
  f(kWorldCommand);
  f(kCollision);
  f(kRobotDescription);
  f(kMobileState);
  f(kRangeScan);
  f(kDriveCommand);
  f(kLocalGoal);
  f(kNavStatus);
  f(kArmState);
  f(kLinkProximity);
  f(kArmTarget);
  f(kJointCommand);
  f(kArmStatus);
  f(kNavRequest);
  f(kPlan);
  f(kStepStatus);
  f(kMissionStatus);
  f(kTopologicalMap);
  f(kHeartbeat);
  f(kPing);
  f(kPong);
  f(kLoggerStatus);
}

}  // namespace topics
}  // namespace fzm::dds
