#pragma once
// fzm-sim's DDS endpoints (SimNode::Endpoints: a writer or reader per topic)
// and what the readers hand to the stepping thread (SimNode::Inbox). Private
// to fzm_sim_node.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fzm/contract/catalogue.hpp"
#include "fzm/dds/participant.hpp"
#include "fzm/dds/topics.hpp"
#include "fzm/lockstep/lockstep.hpp"
#include "fzm/sim/lockstep.hpp"
#include "fzm/sim/node.hpp"

namespace fzm::sim {

// Written on middleware listener threads, read by the stepping thread: all
// members guarded by `mutex`.
struct SimNode::Inbox {
  std::mutex mutex;
  std::condition_variable cv;
  struct Pending {
    std::uint64_t seq = 0;  // receipt counter; 0 = none yet
    msg::DriveCommand drive;
    msg::JointCommand joint;
  };
  std::map<std::string, Pending, std::less<>> robots;
  std::map<std::string, Pending, std::less<>> arms;
  std::uint64_t received = 0;
  // Which awaited controller has answered which step (configure() makes it
  // before the readers that feed it).
  std::unique_ptr<Lockstep> lockstep;
  std::deque<msg::WorldCommand> world;
  // What the hierarchy wrote (goals, plans, step, mission and navigation
  // statuses), held until the step whose manifest covers it: each folds a
  // digest into the state hash, a mission status may report an arrival.
  struct Observed {
    std::uint64_t digest = 0;  // 0: from a writer outside the lockstep, not hashed (its timing is not a fact)
    std::string arrived;       // robot whose mission (request 1) arrived, or ""
  };
  lockstep::HeldInputs<Observed> hierarchy{contract::topic_rank, contract::keeps_newest_only};
  // Each awaited logger's latest status (--await-logger), by name.
  struct Logger {
    bool seen = false;
    bool ready = false;
    dds::GuidPrefix participant{};
    std::vector<std::string> topics;  // recorded
  };
  std::map<std::string, Logger, std::less<>> loggers;
};

struct SimNode::Endpoints {
  // The readers write into `inbox`; with `await_logger` not empty, also a
  // reader of those loggers' statuses.
  Endpoints(dds::Participant& p, Inbox& inbox, const std::vector<std::string>& await_logger);

  // Every writer of this node with its topic's name.
  std::vector<std::pair<std::string_view, const dds::WriterBase*>> writers() const;

  dds::Writer<msg::Clock> clock;
  dds::Writer<msg::WorldObstacles> world;
  dds::Writer<msg::CollisionEvent> collision;
  dds::Writer<msg::SafetyEvent> safety;
  dds::Writer<msg::RobotDescription> description;  // description.cpp
  dds::Writer<msg::MobileState> mobile_state;
  dds::Writer<msg::RangeScan> scan;
  dds::Writer<msg::ArmState> arm_state;
  dds::Writer<msg::LinkProximity> proximity;
  dds::Writer<msg::LocalGoal> local_goal;
  dds::Writer<msg::ArmTarget> arm_target;
  dds::Writer<msg::NavigationRequest> nav_request;
  dds::Reader<msg::DriveCommand> drive;
  dds::Reader<msg::JointCommand> joint;
  dds::Reader<msg::WorldCommand> world_command;
  dds::Reader<msg::MissionStatus> mission;
  dds::Reader<msg::StepAck> step_ack;
  dds::Reader<msg::LocalGoal> goal_seen;  // the scenario's and the planner's goals
  dds::Reader<msg::NavigationStatus> nav_status;
  dds::Reader<msg::Plan> plan;
  dds::Reader<msg::StepStatus> step_status;
  std::unique_ptr<dds::Reader<msg::LoggerStatus>> logger_status;  // --await-logger only
  // Applied receipts per robot / arm (the stepping thread only).
  std::map<std::string, std::uint64_t> applied;
};

}  // namespace fzm::sim
