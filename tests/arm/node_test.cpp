// fzm-arm as a black box over DDS: this test plays the simulator (ArmState,
// LinkProximity, ArmTarget for several arms, in lockstep) and checks the
// JointCommand and ArmStatus topics. Only the contract of docs/arm.md is
// used (default parameters, no options), so FZM_ARM_BIN can name a
// replacement component and run the same tests.
#include <gtest/gtest.h>

#include <map>
#include <mutex>
#include <optional>

#include "fzm/dds/participant.hpp"
#include "fzm/testing/harness.hpp"

namespace {

using namespace std::chrono_literals;
namespace msg = fzm::msg;
namespace topics = fzm::dds::topics;
using fzm::testing::command_for;
using fzm::testing::wait_until;

constexpr double kPi = 3.14159265358979323846;

class SimPeer {
 public:
  explicit SimPeer(int domain)
      : participant_({.domain_id = domain, .name = "arm-node-test"}),
        state_(participant_, topics::kArmState),
        proximity_(participant_, topics::kLinkProximity),
        target_(participant_, topics::kArmTarget),
        commands_(participant_, topics::kJointCommand,
                  [this](const msg::JointCommand& c, const fzm::dds::SampleMeta&) {
                    std::lock_guard lock(m_);
                    cmd_[{c.arm_id().to_string(), c.step()}] = c;
                    last_cmd_[c.arm_id().to_string()] = c;
                  }),
        status_(participant_, topics::kArmStatus,
                [this](const msg::ArmStatus& s, const fzm::dds::SampleMeta&) {
                  std::lock_guard lock(m_);
                  status_by_step_[{s.arm_id().to_string(), s.step()}] = s;
                  last_status_[s.arm_id().to_string()] = s;
                }) {}

  bool matched(std::chrono::milliseconds timeout) {
    return state_.wait_for_matched(1, timeout) && proximity_.wait_for_matched(1, timeout) &&
           commands_.wait_for_matched(1, timeout) && status_.wait_for_matched(1, timeout);
  }

  void target(const std::string& arm, std::uint32_t id, std::vector<double> q, double tol) {
    msg::ArmTarget t;
    t.arm_id(arm);
    t.target_id(id);
    t.joint_target_rad(q);
    t.tolerance_rad(tol);
    target_.write(t);
  }

  void state(const std::string& arm, std::uint64_t step, std::vector<double> q) {
    msg::ArmState s;
    s.arm_id(arm);
    s.step(step);
    s.stamp_ns(static_cast<std::int64_t>(step) * 20'000'000);
    s.joint_velocity_radps(std::vector<double>(q.size(), 0.0));
    s.joint_position_rad(std::move(q));
    state_.write(s);
  }

  void proximity(const std::string& arm, std::uint64_t step, std::vector<msg::LinkDistance> links) {
    msg::LinkProximity p;
    p.arm_id(arm);
    p.step(step);
    p.stamp_ns(static_cast<std::int64_t>(step) * 20'000'000);
    p.horizon_m(0.25);
    p.links(std::move(links));
    proximity_.write(p);
  }

  static std::vector<msg::LinkDistance> clear(std::size_t n) {
    std::vector<msg::LinkDistance> v(n);
    for (auto& d : v) {
      d.left_detected(false);
      d.left_m(-0.25);
      d.right_detected(false);
      d.right_m(0.25);
    }
    return v;
  }

  void clear_received() {
    std::lock_guard lock(m_);
    cmd_.clear();
    status_by_step_.clear();
  }

  std::optional<msg::JointCommand> command(const std::string& arm, std::uint64_t step) {
    std::lock_guard lock(m_);
    auto it = cmd_.find({arm, step});
    if (it == cmd_.end()) return std::nullopt;
    return it->second;
  }
  std::optional<msg::ArmStatus> status(const std::string& arm, std::uint64_t step) {
    std::lock_guard lock(m_);
    auto it = status_by_step_.find({arm, step});
    if (it == status_by_step_.end()) return std::nullopt;
    return it->second;
  }
  std::optional<msg::ArmStatus> last_status(const std::string& arm) {
    std::lock_guard lock(m_);
    auto it = last_status_.find(arm);
    if (it == last_status_.end()) return std::nullopt;
    return it->second;
  }
  std::optional<msg::JointCommand> last_command(const std::string& arm) {
    std::lock_guard lock(m_);
    auto it = last_cmd_.find(arm);
    if (it == last_cmd_.end()) return std::nullopt;
    return it->second;
  }
  std::optional<msg::JointCommand> wait_command(const std::string& arm, std::uint64_t step,
                                                std::chrono::milliseconds timeout = 5s) {
    std::optional<msg::JointCommand> c;
    wait_until([&] { return (c = command(arm, step)).has_value(); }, timeout);
    return c;
  }
  std::optional<msg::ArmStatus> wait_status(const std::string& arm, std::uint64_t step,
                                            std::chrono::milliseconds timeout = 5s) {
    std::optional<msg::ArmStatus> s;
    wait_until([&] { return (s = status(arm, step)).has_value(); }, timeout);
    return s;
  }

 private:
  fzm::dds::Participant participant_;
  fzm::dds::Writer<msg::ArmState> state_;
  fzm::dds::Writer<msg::LinkProximity> proximity_;
  fzm::dds::Writer<msg::ArmTarget> target_;
  std::mutex m_;
  std::map<std::pair<std::string, std::uint64_t>, msg::JointCommand> cmd_;
  std::map<std::string, msg::JointCommand> last_cmd_;
  std::map<std::pair<std::string, std::uint64_t>, msg::ArmStatus> status_by_step_;
  std::map<std::string, msg::ArmStatus> last_status_;
  fzm::dds::Reader<msg::JointCommand> commands_;
  fzm::dds::Reader<msg::ArmStatus> status_;
};

struct ArmNode : ::testing::Test {
  fzm::testing::DomainLease domain;
  fzm::testing::ProcessGroup procs{domain.id()};
  SimPeer sim{domain.id()};
  void SetUp() override {
    procs.start("arm", command_for("fzm-arm"));
    ASSERT_TRUE(sim.matched(20s)) << "fzm-arm did not match the arm topics";
  }
};

// Two arms through one process, in lockstep: each step is answered for
// each arm with step == the state's step; a target on the left (CCW) gives
// positive commands, on the right negative; status MOVING then ARRIVED.
TEST_F(ArmNode, AnswersEveryStepOfSeveralArmsInLockstep) {
  sim.target("left_arm", 11, {1.0, 1.0, 1.0}, 0.02);
  sim.target("right_arm", 12, {-1.0, -1.0, -1.0}, 0.02);
  // The latched target may arrive after the first state: allow a few steps.
  std::uint64_t step = 0;
  for (; step < 50; ++step) {
    for (const char* arm : {"left_arm", "right_arm"}) {
      sim.state(arm, step, {0.0, 0.0, 0.0});
      sim.proximity(arm, step, SimPeer::clear(3));
    }
    const auto a = sim.wait_command("left_arm", step);
    const auto b = sim.wait_command("right_arm", step);
    ASSERT_TRUE(a && b) << "no command for step " << step;
    ASSERT_EQ(a->motor_command().size(), 3u);
    ASSERT_EQ(b->motor_command().size(), 3u);
    const auto sa = sim.wait_status("left_arm", step);
    ASSERT_TRUE(sa);
    if (sa->state() == msg::ARM_MOVING) {
      const auto sb = sim.wait_status("right_arm", step);
      ASSERT_TRUE(sb);
      if (sb->state() == msg::ARM_MOVING) break;
    }
  }
  ASSERT_LT(step, 50u) << "the targets never took effect";
  const auto a = sim.command("left_arm", step), b = sim.command("right_arm", step);
  for (int j = 0; j < 3; ++j) {
    EXPECT_GT(a->motor_command()[j], 0.1) << j;
    EXPECT_LT(b->motor_command()[j], -0.1) << j;
    EXPECT_LE(std::abs(a->motor_command()[j]), 1.0);
  }
  EXPECT_GT(a->valid_for_s(), 0.0);
  const auto sa = sim.status("left_arm", step);
  EXPECT_EQ(sa->target_id(), 11u);
  EXPECT_NEAR(sa->distance_to_target_rad(), 1.0, 1e-9);

  ++step;
  sim.state("left_arm", step, {1.005, 0.99, 1.0});
  sim.proximity("left_arm", step, SimPeer::clear(3));
  const auto arrived = sim.wait_status("left_arm", step);
  ASSERT_TRUE(arrived);
  EXPECT_EQ(arrived->state(), msg::ARM_ARRIVED);
  EXPECT_NEAR(arrived->distance_to_target_rad(), 0.01, 1e-9);
}

// A step is answered only when both its state and its proximity are in.
TEST_F(ArmNode, WaitsForBothHalvesOfAStep) {
  sim.target("solo", 1, {kPi / 2, 0.0, 0.0}, 0.02);
  sim.state("solo", 0, {0.0, 0.0, 0.0});
  sim.proximity("solo", 0, SimPeer::clear(3));
  ASSERT_TRUE(sim.wait_command("solo", 0));
  sim.state("solo", 1, {0.0, 0.0, 0.0});
  EXPECT_FALSE(sim.wait_command("solo", 1, 500ms)) << "answered step 1 without its proximity";
  sim.proximity("solo", 1, SimPeer::clear(3));
  EXPECT_TRUE(sim.wait_command("solo", 1));
}

// An obstacle close on the left of link 3 pushes link 3 to the right even
// though its target is on the left.
TEST_F(ArmNode, CloseObstacleRepels) {
  sim.target("solo", 1, {0.0, 0.0, 1.0}, 0.02);
  auto links = SimPeer::clear(3);
  links[2].left_detected(true);
  links[2].left_m(-0.02);
  std::optional<msg::ArmStatus> st;
  std::uint64_t step = 0;
  for (; step < 50; ++step) {
    sim.state("solo", step, {0.0, 0.0, 0.0});
    sim.proximity("solo", step, links);
    st = sim.wait_status("solo", step);
    ASSERT_TRUE(st);
    if (st->target_id() == 1u) break;
  }
  const auto c = sim.command("solo", step);
  ASSERT_TRUE(c);
  EXPECT_LT(c->motor_command()[2], -0.1);
}

// Without a target the arm is IDLE and holds still.
TEST_F(ArmNode, IdleWithoutTarget) {
  sim.state("lazy", 0, {0.3, -0.2, 0.1});
  sim.proximity("lazy", 0, SimPeer::clear(3));
  const auto c = sim.wait_command("lazy", 0);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->motor_command(), (std::vector<double>{0.0, 0.0, 0.0}));
  const auto s = sim.wait_status("lazy", 0);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->state(), msg::ARM_IDLE);
}

// When the inputs stop, the node commands zero motion and reports STOPPED
// (default input deadline: 1 s).
TEST_F(ArmNode, ZeroMotionWhenInputsStop) {
  sim.target("solo", 1, {1.0, 1.0, 1.0}, 0.02);
  for (std::uint64_t step = 0; step < 5; ++step) {
    sim.state("solo", step, {0.0, 0.0, 0.0});
    sim.proximity("solo", step, SimPeer::clear(3));
    ASSERT_TRUE(sim.wait_command("solo", step));
  }
  ASSERT_TRUE(wait_until(
      [&] {
        const auto s = sim.last_status("solo");
        return s && s->state() == msg::ARM_STOPPED;
      },
      5s));
  const auto c = sim.last_command("solo");
  ASSERT_TRUE(c);
  EXPECT_EQ(c->motor_command(), (std::vector<double>{0.0, 0.0, 0.0}));
  // Inputs back: moving again.
  sim.state("solo", 5, {0.0, 0.0, 0.0});
  sim.proximity("solo", 5, SimPeer::clear(3));
  const auto s = sim.wait_status("solo", 5);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->state(), msg::ARM_MOVING);
}

// An arm whose joint count does not fit the controller gets zero motion of
// its own size and STOPPED, every step (lockstep goes on).
TEST_F(ArmNode, ArmThatDoesNotFitIsStopped) {
  sim.target("odd", 1, {1.0, 1.0}, 0.02);
  sim.state("odd", 0, {0.0, 0.0});
  sim.proximity("odd", 0, SimPeer::clear(2));
  const auto c = sim.wait_command("odd", 0);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->motor_command(), (std::vector<double>{0.0, 0.0}));
  const auto s = sim.wait_status("odd", 0);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->state(), msg::ARM_STOPPED);
}

}  // namespace

namespace {
// The simulator sends a step again while an answer is missing: the node
// answers it again, with the same command.
TEST_F(ArmNode, RepeatsTheAnswerToARepeatedStep) {
  sim.target("solo", 1, {1.0, -1.0, 0.5}, 0.02);
  std::optional<msg::ArmStatus> st;
  std::uint64_t step = 0;
  for (; step < 50; ++step) {
    sim.state("solo", step, {0.0, 0.0, 0.0});
    sim.proximity("solo", step, SimPeer::clear(3));
    st = sim.wait_status("solo", step);
    ASSERT_TRUE(st);
    if (st->target_id() == 1u) break;
  }
  const auto first = sim.wait_command("solo", step);
  ASSERT_TRUE(first);
  sim.clear_received();
  sim.state("solo", step, {0.0, 0.0, 0.0});
  sim.proximity("solo", step, SimPeer::clear(3));
  const auto again = sim.wait_command("solo", step);
  ASSERT_TRUE(again) << "a repeated step was not answered again";
  EXPECT_EQ(again->motor_command(), first->motor_command());
}
}  // namespace
