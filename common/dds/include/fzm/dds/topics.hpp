#pragma once
// The topic catalogue bound to DDS: each entry of fzm/contract/topics.hpp
// (names, types, QoS, rates, who publishes — plain data) paired with its
// generated type support, so readers and writers are typed by the topic.

#include <cstddef>
#include <string_view>

#include "fzm/contract/topics.hpp"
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

#define FZM_DDS_TYPE(NAME)                     \
  template <>                                  \
  struct PubSubTypeOf<::fzm::msg::NAME> {      \
    using type = ::fzm::msg::NAME##PubSubType; \
  }

FZM_DDS_TYPE(Clock);
FZM_DDS_TYPE(StepAck);
FZM_DDS_TYPE(WorldObstacles);
FZM_DDS_TYPE(WorldCommand);
FZM_DDS_TYPE(CollisionEvent);
FZM_DDS_TYPE(RobotDescription);
FZM_DDS_TYPE(MobileState);
FZM_DDS_TYPE(RangeScan);
FZM_DDS_TYPE(DriveCommand);
FZM_DDS_TYPE(LocalGoal);
FZM_DDS_TYPE(NavigationStatus);
FZM_DDS_TYPE(TrackedObstacles);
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
FZM_DDS_TYPE(SafetyEvent);
#undef FZM_DDS_TYPE

using contract::TopicSpec;

template <class T>
struct Topic {
  using Type = T;
  using PubSubType = typename PubSubTypeOf<T>::type;
  TopicSpec spec;
};

namespace topics {
using namespace ::fzm::msg;

inline constexpr Topic<Clock> kClock{contract::topics::kClock};
inline constexpr Topic<StepAck> kStepAck{contract::topics::kStepAck};
inline constexpr Topic<WorldObstacles> kWorld{contract::topics::kWorld};
inline constexpr Topic<WorldCommand> kWorldCommand{contract::topics::kWorldCommand};
inline constexpr Topic<CollisionEvent> kCollision{contract::topics::kCollision};
inline constexpr Topic<RobotDescription> kRobotDescription{contract::topics::kRobotDescription};
inline constexpr Topic<MobileState> kMobileState{contract::topics::kMobileState};
inline constexpr Topic<RangeScan> kRangeScan{contract::topics::kRangeScan};
inline constexpr Topic<DriveCommand> kDriveCommand{contract::topics::kDriveCommand};
inline constexpr Topic<LocalGoal> kLocalGoal{contract::topics::kLocalGoal};
inline constexpr Topic<NavigationStatus> kNavStatus{contract::topics::kNavStatus};
inline constexpr Topic<TrackedObstacles> kTracks{contract::topics::kTracks};
inline constexpr Topic<ArmState> kArmState{contract::topics::kArmState};
inline constexpr Topic<LinkProximity> kLinkProximity{contract::topics::kLinkProximity};
inline constexpr Topic<ArmTarget> kArmTarget{contract::topics::kArmTarget};
inline constexpr Topic<JointCommand> kJointCommand{contract::topics::kJointCommand};
inline constexpr Topic<ArmStatus> kArmStatus{contract::topics::kArmStatus};
inline constexpr Topic<NavigationRequest> kNavRequest{contract::topics::kNavRequest};
inline constexpr Topic<Plan> kPlan{contract::topics::kPlan};
inline constexpr Topic<StepStatus> kStepStatus{contract::topics::kStepStatus};
inline constexpr Topic<MissionStatus> kMissionStatus{contract::topics::kMissionStatus};
inline constexpr Topic<TopologicalMap> kTopologicalMap{contract::topics::kTopologicalMap};
inline constexpr Topic<Heartbeat> kHeartbeat{contract::topics::kHeartbeat};
inline constexpr Topic<PingSample> kPing{contract::topics::kPing};
inline constexpr Topic<PingSample> kPong{contract::topics::kPong};
inline constexpr Topic<LoggerStatus> kLoggerStatus{contract::topics::kLoggerStatus};
inline constexpr Topic<SafetyEvent> kSafetyEvent{contract::topics::kSafetyEvent};

// Calls f(topic) for every topic of the catalogue, with its static type, so
// tools that handle all topics (logger, `fzm topics`, docs) cannot drift.
template <class F>
constexpr void for_each_topic(F&& f) {
  f(kClock);
  f(kStepAck);
  f(kWorld);
  f(kWorldCommand);
  f(kCollision);
  f(kRobotDescription);
  f(kMobileState);
  f(kRangeScan);
  f(kDriveCommand);
  f(kLocalGoal);
  f(kNavStatus);
  f(kTracks);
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
  f(kSafetyEvent);
}

namespace detail {
// for_each_topic() visits the contract's topics, all of them, in its order.
consteval bool runs_in_contract_order() {
  std::size_t i = 0;
  bool same = true;
  for_each_topic([&](const auto& topic) {
    same = same && i < contract::topics::kAll.size() && contract::topics::kAll[i]->name == topic.spec.name;
    ++i;
  });
  return same && i == contract::topics::kAll.size();
}
static_assert(runs_in_contract_order(),
              "fzm::dds::topics::for_each_topic must list contract::topics::kAll in order");
}  // namespace detail

}  // namespace topics
}  // namespace fzm::dds
