// fzm-test-controller: a scripted controller for the simulator's tests and
// for `fzm run` before the real services exist. It answers every step's
// state with a command stamped with that step, over DDS:
//   fixed  — the same drive / joint command every step;
//   goal   — steer straight at the scenario's LocalGoal / ArmTarget (no
//            avoidance: a stand-in, not a navigator).
// Fault injection for tests: --silent-from STEP stops answering, --bad-at
// STEP sends one NaN command.
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>

#include <spdlog/spdlog.h>

#include "fzm/app/service.hpp"
#include "fzm/dds/participant.hpp"
#include "fzm/dds/topics.hpp"

namespace {

namespace topics = fzm::dds::topics;
namespace msg = fzm::msg;

double wrap(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

class TestController : public fzm::app::Service {
 public:
  void add_options(CLI::App& app) override {
    app.add_option("--mode", mode_, "fixed or goal")
        ->check(CLI::IsMember({"fixed", "goal"}))
        ->capture_default_str();
    app.add_option("--delta-heading", delta_heading_, "fixed: rad per step")->capture_default_str();
    app.add_option("--delta-speed", delta_speed_, "fixed: m/s per step")->capture_default_str();
    app.add_option("--tau", tau_, "fixed: motor command per joint")->delimiter(',');
    app.add_option("--valid-for", valid_for_, "seconds each command is valid")->capture_default_str();
    app.add_option("--silent-from", silent_from_, "stop answering from this step on");
    app.add_option("--bad-at", bad_at_, "send a NaN command at this step");
    app.add_option("--lockstep-name", lockstep_name_,
                   "also acknowledge each answered step on fzm/sim/step_ack under this name (a lockstep "
                   "participant with no outputs but its commands)");
  }

  void configure(fzm::app::ServiceContext& context) override {
    auto& p = context.participant;
    drive_ = std::make_unique<fzm::dds::Writer<msg::DriveCommand>>(p, topics::kDriveCommand);
    joint_ = std::make_unique<fzm::dds::Writer<msg::JointCommand>>(p, topics::kJointCommand);
    ack_ = std::make_unique<fzm::dds::Writer<msg::StepAck>>(p, topics::kStepAck);
    goals_ = std::make_unique<fzm::dds::Reader<msg::LocalGoal>>(
        p, topics::kLocalGoal, [this](const msg::LocalGoal& g, const fzm::dds::SampleMeta&) {
          std::lock_guard lock(mutex_);
          goals_by_robot_[g.robot_id().to_string()] = g;
        });
    targets_ = std::make_unique<fzm::dds::Reader<msg::ArmTarget>>(
        p, topics::kArmTarget, [this](const msg::ArmTarget& t, const fzm::dds::SampleMeta&) {
          std::lock_guard lock(mutex_);
          targets_by_arm_[t.arm_id().to_string()] = t;
        });
    states_ = std::make_unique<fzm::dds::Reader<msg::MobileState>>(
        p, topics::kMobileState,
        [this](const msg::MobileState& s, const fzm::dds::SampleMeta&) { answer(s); });
    arms_ = std::make_unique<fzm::dds::Reader<msg::ArmState>>(
        p, topics::kArmState, [this](const msg::ArmState& s, const fzm::dds::SampleMeta&) { answer(s); });
  }

  int run(fzm::app::ServiceContext& context) override {
    context.shutdown.wait();
    return 0;
  }

  void cleanup() override {
    arms_.reset();
    states_.reset();
    targets_.reset();
    goals_.reset();
    ack_.reset();
    joint_.reset();
    drive_.reset();
  }

 private:
  bool silent(std::uint64_t step) const { return silent_from_ && step >= *silent_from_; }

  // The scenario's latched LocalGoal and step 0's state come from different
  // writers, so DDS may deliver the state first. Answering it without the
  // goal would make the run depend on that race (SimNode.
  // LockstepRunsAreDeterministic compares two runs' hashes), so for the
  // first second after a robot's first state, a state without a goal goes
  // unanswered: fzm-sim re-sends the step every 0.25 s until it is. After
  // that the robot stands still, as a scenario without goals wants.
  bool awaiting_goal(const std::string& robot) {
    std::lock_guard lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    const auto [it, first] = first_state_.emplace(robot, now);
    return first || now - it->second < std::chrono::seconds(1);
  }
  bool bad(std::uint64_t step) const { return bad_at_ && step == *bad_at_; }

  // Stateless: a repeated step gets the same answer.
  void answer(const msg::MobileState& s) {
    if (silent(s.step())) return;
    msg::DriveCommand c;
    c.robot_id(s.robot_id());
    c.step(s.step());
    c.stamp_ns(s.stamp_ns());
    c.valid_for_s(valid_for_);
    c.delta_heading_rad(delta_heading_);
    c.delta_speed_mps(delta_speed_);
    if (mode_ == "goal") {
      std::optional<msg::LocalGoal> goal;
      {
        std::lock_guard lock(mutex_);
        if (auto it = goals_by_robot_.find(s.robot_id().to_string()); it != goals_by_robot_.end())
          goal = it->second;
      }
      if (!goal && awaiting_goal(s.robot_id().to_string())) return;  // fzm-sim re-sends the step
      if (!goal) {  // no LocalGoal (e.g. a mission scenario without a planner): stand still
        c.delta_heading_rad(0.0);
        c.delta_speed_mps(-s.speed_mps());
        drive_->write(c);
        acknowledge(s.step());
        return;
      }
      const double dx = goal->position().x_m() - s.pose().x_m(), dy = goal->position().y_m() - s.pose().y_m();
      const double dist = std::hypot(dx, dy);
      c.delta_heading_rad(std::clamp(wrap(std::atan2(dy, dx) - s.pose().theta_rad()), -0.3, 0.3));
      const double want = std::min(goal->max_speed_mps(), 0.8 * dist);
      c.delta_speed_mps(std::clamp(want - s.speed_mps(), -0.5, 0.5));
    }
    if (bad(s.step())) c.delta_heading_rad(std::numeric_limits<double>::quiet_NaN());
    drive_->write(c);
    acknowledge(s.step());
  }

  void acknowledge(std::uint64_t step) {
    if (lockstep_name_.empty()) return;
    msg::StepAck a;
    a.participant(lockstep_name_);
    a.step(step);
    ack_->write(a);
  }

  void answer(const msg::ArmState& s) {
    if (silent(s.step())) return;
    msg::JointCommand c;
    c.arm_id(s.arm_id());
    c.step(s.step());
    c.stamp_ns(s.stamp_ns());
    c.valid_for_s(valid_for_);
    std::vector<double> tau(s.joint_position_rad().size(), 0.0);
    for (std::size_t j = 0; j < tau.size() && j < tau_.size(); ++j) tau[j] = tau_[j];
    if (mode_ == "goal") {
      std::optional<msg::ArmTarget> target;
      {
        std::lock_guard lock(mutex_);
        if (auto it = targets_by_arm_.find(s.arm_id().to_string()); it != targets_by_arm_.end())
          target = it->second;
      }
      if (!target) {  // no target: hold still
        c.motor_command(tau);
        joint_->write(c);
        acknowledge(s.step());
        return;
      }
      for (std::size_t j = 0; j < tau.size() && j < target->joint_target_rad().size(); ++j) {
        tau[j] = std::clamp(2.0 * (target->joint_target_rad()[j] - s.joint_position_rad()[j]), -1.0, 1.0);
      }
    }
    if (bad(s.step()) && !tau.empty()) tau[0] = std::numeric_limits<double>::infinity();
    c.motor_command(tau);
    joint_->write(c);
    acknowledge(s.step());
  }

  std::string mode_ = "fixed";
  double delta_heading_ = 0.0;
  double delta_speed_ = 0.0;
  std::vector<double> tau_;
  double valid_for_ = 0.5;
  std::optional<std::uint64_t> silent_from_;
  std::optional<std::uint64_t> bad_at_;
  std::mutex mutex_;  // guards the two maps (written and read on listener threads)
  std::map<std::string, msg::LocalGoal> goals_by_robot_;
  std::map<std::string, std::chrono::steady_clock::time_point> first_state_;
  std::map<std::string, msg::ArmTarget> targets_by_arm_;
  std::unique_ptr<fzm::dds::Writer<msg::DriveCommand>> drive_;
  std::unique_ptr<fzm::dds::Writer<msg::JointCommand>> joint_;
  std::unique_ptr<fzm::dds::Writer<msg::StepAck>> ack_;
  std::string lockstep_name_;
  std::unique_ptr<fzm::dds::Reader<msg::LocalGoal>> goals_;
  std::unique_ptr<fzm::dds::Reader<msg::ArmTarget>> targets_;
  std::unique_ptr<fzm::dds::Reader<msg::MobileState>> states_;
  std::unique_ptr<fzm::dds::Reader<msg::ArmState>> arms_;
};

}  // namespace

int main(int argc, char** argv) {
  TestController controller;
  return fzm::app::run_service(argc, argv, {"fzm-test-controller", "Scripted controller for simulator tests"},
                               controller);
}
