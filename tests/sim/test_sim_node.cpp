// fzm-sim over DDS, as separate processes. Its contract (docs/sim.md,
// "Topic contract"): each clause of the conformance kit (common/conform, the
// same clauses `fzm conform simulator` runs) is one test,
// SimulatorContract/Holds/<clause>; FZM_SIM_BIN runs them against a
// replacement. Then what is fzm-sim's own (the arm model's numbers, the
// logger handshake, determinism): the simulator and the scripted controller
// in lockstep, the test watching the topics on the same domain.
#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <set>
#include <sstream>

#include "fzm/dds/participant.hpp"
#include "fzm/dds/topics.hpp"
#include "fzm/sim/summary.hpp"
#include "fzm/testing/conform.hpp"
#include "fzm/testing/harness.hpp"

namespace fzm::sim {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
namespace topics = dds::topics;

const fs::path kData = fs::path(FZM_SOURCE_DIR) / "tests" / "sim" / "data";
const fs::path kScenarios = fs::path(FZM_SOURCE_DIR) / "scenarios";

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path temp_file(const std::string& name) {
  const auto dir = fs::temp_directory_path() / ("fzm-sim-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

struct Run {
  process::ExitStatus status;
  Summary summary;
};

// Runs fzm-sim on `scenario` with the scripted controller (`controller_args`),
// waits for the sim to end by itself, and reads its summary.
// `before_sim`, if set, runs once the controller is started and before
// fzm-sim is.
Run run_sim(testing::ProcessGroup& procs, const fs::path& scenario,
            const std::vector<std::string>& controller_args, const std::vector<std::string>& sim_args = {},
            std::chrono::milliseconds timeout = 60s, const std::function<void()>& before_sim = {}) {
  static std::atomic<int> counter{0};
  const auto summary = temp_file("summary-" + std::to_string(counter++) + ".json");
  std::vector<std::string> args{"--scenario",     scenario.string(), "--summary",
                                summary.string(), "--log-level",     "warn"};
  args.insert(args.end(), sim_args.begin(), sim_args.end());
  const auto tag = std::to_string(counter.load());
  if (!controller_args.empty()) {
    auto cargs = controller_args;
    cargs.insert(cargs.end(), {"--log-level", "warn"});
    procs.start("controller" + tag, testing::command_for("fzm-test-controller", cargs));
  }
  if (before_sim) before_sim();
  auto& sim = procs.start("sim" + tag, testing::command_for("fzm-sim", args));
  Run run;
  const auto status = sim.wait_for(timeout);
  EXPECT_TRUE(status.has_value()) << "fzm-sim did not end within the timeout";
  if (!status) return run;
  run.status = *status;
  if (fs::exists(summary)) run.summary = summary_from_json(read(summary));
  return run;
}

class SimulatorContract : public fzm::testing::ClauseTest {};

TEST_P(SimulatorContract, Holds) {
  expect_clause_holds("simulator", "fzm-sim");
}

INSTANTIATE_TEST_SUITE_P(Clauses, SimulatorContract,
                         ::testing::ValuesIn(fzm::testing::clause_ids("simulator")),
                         fzm::testing::clause_test_name);

// --await-logger (fzm run --record): step 0 waits until the named logger
// says ready and every writer of fzm-sim on a topic it records has matched
// a reader of the logger's participant. This participant plays the logger,
// and a second awaited name (fzm run --await).
TEST(SimNode, AwaitedLoggerHoldsStepZeroUntilBothEndsAreMatched) {
  testing::DomainLease domain;
  dds::Participant participant({.domain_id = domain.id(), .name = "fake-logger"});
  std::mutex mutex;
  std::vector<std::uint64_t> clock_steps;  // guarded by mutex
  dds::Reader<msg::Clock> clock(participant, topics::kClock,
                                [&](const msg::Clock& c, const dds::SampleMeta&) {
                                  std::lock_guard lock(mutex);
                                  clock_steps.push_back(c.step());
                                },
                                {.depth = 0});
  dds::Reader<msg::MobileState> state(participant, topics::kMobileState);
  dds::Writer<msg::LoggerStatus> status_writer(participant, topics::kLoggerStatus);
  auto status = [&](const std::string& name, bool ready, const std::vector<std::string>& recorded) {
    msg::LoggerStatus s;
    s.name(name);
    s.ready(ready);
    for (const auto& t : recorded) {
      msg::LoggerTopicCount c;
      c.topic(t);
      s.topics().push_back(c);
    }
    ASSERT_TRUE(status_writer.write(s));
  };
  auto stepped = [&](std::chrono::milliseconds within) {
    return testing::wait_until(
        [&] {
          std::lock_guard lock(mutex);
          return !clock_steps.empty();
        },
        within);
  };
  testing::ProcessGroup procs(domain.id());
  procs.start("controller",
              testing::command_for("fzm-test-controller", {"--delta-speed", "0.01", "--log-level", "warn"}));
  const auto summary = temp_file("await-logger.json");
  auto& sim = procs.start(
      "sim", testing::command_for("fzm-sim", {"--scenario", (kData / "hall_wall.yaml").string(), "--summary",
                                              summary.string(), "--step-limit", "20", "--await-logger",
                                              "fake", "--await-logger", "bridge", "--log-level", "warn"}));
  ASSERT_TRUE(clock.wait_for_matched(1, 30s));
  ASSERT_TRUE(state.wait_for_matched(1, 30s));
  // Not ready yet (and another logger's readiness is not this one's).
  status("bridge", false, {"fzm/sim/clock"});
  status("other", true, {"fzm/sim/clock"});
  status("fake", false, {"fzm/sim/clock", "fzm/mobile/state"});
  EXPECT_FALSE(stepped(1500ms)) << "stepped before the logger was ready";
  // Ready, but it records fzm/arm/state and has no reader of it yet: fzm-sim's
  // writer of that topic has not matched the logger.
  status("fake", true, {"fzm/sim/clock", "fzm/mobile/state", "fzm/arm/state"});
  EXPECT_FALSE(stepped(1500ms)) << "stepped before its arm state writer matched the logger";
  dds::Reader<msg::ArmState> arm_state(participant, topics::kArmState);
  // Everything 'fake' needs is there; the second awaited name (an
  // fzm-foxglove, say: docs/foxglove.md) still holds step 0.
  EXPECT_FALSE(stepped(1500ms)) << "stepped before 'bridge' was ready";
  status("bridge", true, {"fzm/sim/clock"});
  EXPECT_TRUE(stepped(30s));
  const auto end = sim.wait_for(60s);
  ASSERT_TRUE(end.has_value());
  EXPECT_EQ(end->code, 3) << end->describe();  // the step limit
  std::lock_guard lock(mutex);
  ASSERT_FALSE(clock_steps.empty());
  EXPECT_EQ(clock_steps.front(), 0U);
}

TEST(SimNode, ArmStateAndProximity) {
  testing::DomainLease domain;
  dds::Participant participant({.domain_id = domain.id(), .name = "test"});
  std::mutex mutex;
  // Before the state reader fzm-sim waits for, so it has matched by then.
  std::optional<msg::RobotDescription> description;
  dds::Reader<msg::RobotDescription> descriptions(
      participant, topics::kRobotDescription, [&](const msg::RobotDescription& d, const dds::SampleMeta&) {
        std::lock_guard lock(mutex);
        description = d;
      });
  std::optional<msg::LinkProximity> first;
  std::optional<msg::ArmTarget> target;
  dds::Reader<msg::LinkProximity> prox(participant, topics::kLinkProximity,
                                       [&](const msg::LinkProximity& p, const dds::SampleMeta&) {
                                         std::lock_guard lock(mutex);
                                         if (p.step() == 0 && !first) first = p;
                                       });
  dds::Reader<msg::ArmState> arm_states(
      participant, topics::kArmState,
      [](const msg::ArmState&, const dds::SampleMeta&) {});  // so the sim waits for this test
  dds::Reader<msg::ArmTarget> targets(participant, topics::kArmTarget,
                                      [&](const msg::ArmTarget& t, const dds::SampleMeta&) {
                                        std::lock_guard lock(mutex);
                                        target = t;
                                      });
  testing::ProcessGroup procs(domain.id());
  const auto run = run_sim(procs, kData / "arm_fixed.yaml", {"--tau", "0.5,0,0"}, {"--min-subscribers", "2"});
  EXPECT_EQ(run.status.code, 3) << run.status.describe();
  ASSERT_EQ(run.summary.arms.size(), 1u);
  // tau 0.5 of 60 deg/s, no lag, 50 steps of 0.02 s: 30 degrees.
  EXPECT_NEAR(run.summary.arms[0].final_joints_rad[0], 30.0 * std::numbers::pi / 180.0, 1e-6);
  ASSERT_TRUE(testing::wait_until(
      [&] {
        std::lock_guard lock(mutex);
        return first && target && description;
      },
      5s))
      << "step 0's proximity " << first.has_value() << ", target " << target.has_value() << ", description "
      << description.has_value();
  std::lock_guard lock(mutex);
  ASSERT_EQ(first->links().size(), 3u);
  // Link 2 from (0.425, 0) to (0.8, 0): the box's lower face at y = 0.1,
  // the link's surface at 0.03: 0.07 on the left.
  EXPECT_TRUE(first->links()[1].left_detected());
  EXPECT_NEAR(first->links()[1].left_m(), -0.07, 1e-6);
  EXPECT_FALSE(first->links()[1].right_detected());
  EXPECT_DOUBLE_EQ(first->links()[1].right_m(), 0.25);
  EXPECT_NEAR(target->joint_target_rad()[0], std::numbers::pi / 2, 1e-12);
  // The arm's description: its links, width and speeds as the world file gives them.
  EXPECT_EQ(description->kind(), msg::ROBOT_ARM);
  EXPECT_EQ(description->id(), "adept");
  EXPECT_EQ(description->arm().link_length_m(), (std::vector<double>{0.425, 0.375, 0.1}));
  EXPECT_DOUBLE_EQ(description->arm().link_radius_m(), 0.03);
  EXPECT_DOUBLE_EQ(description->arm().scan_horizon_m(), 0.25);
  ASSERT_EQ(description->arm().max_joint_speed_radps().size(), 3u);
  EXPECT_NEAR(description->arm().max_joint_speed_radps()[1], std::numbers::pi / 2, 1e-12);
}

// Two lockstep runs of the same scenario give the same state stream.
TEST(SimNode, LockstepRunsAreDeterministic) {
  std::vector<std::string> hashes;
  for (int i = 0; i < 2; ++i) {
    testing::DomainLease domain;
    testing::ProcessGroup procs(domain.id());
    const auto run =
        run_sim(procs, kScenarios / "robuter" / "local_d.yaml",
                {"--mode", "goal", "--lockstep-name", "navigator"}, {"--step-limit", "300"}, 120s);
    EXPECT_EQ(run.status.code, 3) << run.status.describe();
    EXPECT_EQ(run.summary.lockstep_timeouts, 0u);
    hashes.push_back(run.summary.state_hash);
  }
  EXPECT_EQ(hashes[0].size(), 16u);
  EXPECT_EQ(hashes[0], hashes[1]);
}

}  // namespace
}  // namespace fzm::sim
