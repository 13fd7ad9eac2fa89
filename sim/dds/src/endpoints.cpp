#include "endpoints.hpp"

#include <algorithm>

#include "fzm/dds/lockstep_msg.hpp"

namespace fzm::sim {

namespace topics = dds::topics;

namespace {

// A sample of the hierarchy joins the held inputs; fzm-sim's own samples
// (its goals, read back) are in its ledger already.
template <class T>
void observe(SimNode::Inbox& inbox, const dds::Topic<T>& topic, const T& sample, const std::string& key,
             std::string arrived = "") {
  const lockstep::Origin origin = dds::from_msg(sample.origin());
  if (origin.writer == lockstep::kSimulator) return;
  // The digest (a serialization) outside the lock the stepping thread waits
  // on; whom the barrier awaits is fixed at configure().
  const std::uint64_t digest = inbox.lockstep->awaited(origin.writer) ? dds::digest(sample) : 0;
  {
    std::lock_guard lock(inbox.mutex);
    inbox.hierarchy.push(SimNode::Inbox::Observed{digest, std::move(arrived)}, topic.spec.name, key, origin);
  }
  inbox.cv.notify_all();
}

}  // namespace

SimNode::Endpoints::Endpoints(dds::Participant& p, Inbox& inbox, const std::vector<std::string>& await_logger)
    : clock(p, topics::kClock),
      world(p, topics::kWorld),
      collision(p, topics::kCollision),
      safety(p, topics::kSafetyEvent),
      description(p, topics::kRobotDescription),
      mobile_state(p, topics::kMobileState),
      scan(p, topics::kRangeScan),
      arm_state(p, topics::kArmState),
      proximity(p, topics::kLinkProximity),
      local_goal(p, topics::kLocalGoal),
      arm_target(p, topics::kArmTarget),
      nav_request(p, topics::kNavRequest),
      drive(p, topics::kDriveCommand,
            [&inbox](const msg::DriveCommand& c, const dds::SampleMeta&) {
              {
                std::lock_guard lock(inbox.mutex);
                auto& slot = inbox.robots[c.robot_id().to_string()];
                slot.drive = c;
                slot.seq = ++inbox.received;
                inbox.lockstep->answer(Lockstep::robot(c.robot_id().to_string()), c.step());
              }
              inbox.cv.notify_all();
            }),
      joint(p, topics::kJointCommand,
            [&inbox](const msg::JointCommand& c, const dds::SampleMeta&) {
              {
                std::lock_guard lock(inbox.mutex);
                auto& slot = inbox.arms[c.arm_id().to_string()];
                slot.joint = c;
                slot.seq = ++inbox.received;
                inbox.lockstep->answer(Lockstep::arm(c.arm_id().to_string()), c.step());
              }
              inbox.cv.notify_all();
            }),
      world_command(p, topics::kWorldCommand,
                    [&inbox](const msg::WorldCommand& c, const dds::SampleMeta&) {
                      std::lock_guard lock(inbox.mutex);
                      inbox.world.push_back(c);
                    }),
      mission(p, topics::kMissionStatus,
              [&inbox](const msg::MissionStatus& s, const dds::SampleMeta&) {
                const bool arrived = s.state() == msg::MISSION_ARRIVED && s.request_id() == 1;
                observe(inbox, topics::kMissionStatus, s, s.robot_id().to_string(),
                        arrived ? s.robot_id().to_string() : "");
              }),
      step_ack(p, topics::kStepAck,
               [&inbox](const msg::StepAck& a, const dds::SampleMeta&) {
                 {
                   std::lock_guard lock(inbox.mutex);
                   inbox.lockstep->acknowledge(a.participant().to_string(), a.step(),
                                               dds::from_msg(a.outputs()));
                 }
                 inbox.cv.notify_all();
               }),
      goal_seen(p, topics::kLocalGoal,
                [&inbox](const msg::LocalGoal& g, const dds::SampleMeta&) {
                  observe(inbox, topics::kLocalGoal, g, g.robot_id().to_string());
                }),
      nav_status(p, topics::kNavStatus,
                 [&inbox](const msg::NavigationStatus& n, const dds::SampleMeta&) {
                   observe(inbox, topics::kNavStatus, n, n.robot_id().to_string());
                 }),
      plan(p, topics::kPlan,
           [&inbox](const msg::Plan& m, const dds::SampleMeta&) {
             observe(inbox, topics::kPlan, m, m.robot_id().to_string());
           }),
      step_status(p, topics::kStepStatus, [&inbox](const msg::StepStatus& m, const dds::SampleMeta&) {
        observe(inbox, topics::kStepStatus, m, m.robot_id().to_string());
      }) {
  if (await_logger.empty()) return;
  logger_status = std::make_unique<dds::Reader<msg::LoggerStatus>>(
      p, topics::kLoggerStatus, [&inbox, await_logger](const msg::LoggerStatus& s, const dds::SampleMeta& m) {
        const auto name = s.name().to_string();
        if (std::find(await_logger.begin(), await_logger.end(), name) == await_logger.end()) return;
        std::lock_guard lock(inbox.mutex);
        auto& logger = inbox.loggers[name];
        logger.seen = true;
        logger.ready = s.ready();
        std::copy_n(m.writer_guid.begin(), logger.participant.size(), logger.participant.begin());
        logger.topics.clear();
        for (const auto& t : s.topics()) logger.topics.push_back(t.topic());
      });
}

std::vector<std::pair<std::string_view, const dds::WriterBase*>> SimNode::Endpoints::writers() const {
  return {{topics::kClock.spec.name, &clock},
          {topics::kWorld.spec.name, &world},
          {topics::kCollision.spec.name, &collision},
          {topics::kSafetyEvent.spec.name, &safety},
          {topics::kRobotDescription.spec.name, &description},
          {topics::kMobileState.spec.name, &mobile_state},
          {topics::kRangeScan.spec.name, &scan},
          {topics::kArmState.spec.name, &arm_state},
          {topics::kLinkProximity.spec.name, &proximity},
          {topics::kLocalGoal.spec.name, &local_goal},
          {topics::kArmTarget.spec.name, &arm_target},
          {topics::kNavRequest.spec.name, &nav_request}};
}

}  // namespace fzm::sim
