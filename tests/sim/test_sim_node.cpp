// fzm-sim over DDS, as separate processes: the simulator and the scripted
// controller in lockstep, the test watching the topics on the same domain.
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

TEST(SimNode, LockstepRunReachesTheGoal) {
  testing::DomainLease domain;
  dds::Participant participant({.domain_id = domain.id(), .name = "test"});
  std::mutex mutex;
  std::vector<std::uint64_t> state_steps, scan_steps, cmd_steps;
  std::vector<std::uint64_t> clock_steps;
  bool last_clock_running = true;
  // The test must see every sample, not only the newest.
  dds::EndpointOptions keep_all;
  keep_all.depth = 0;
  dds::Reader<msg::MobileState> states(
      participant, topics::kMobileState,
      [&](const msg::MobileState& s, const dds::SampleMeta&) {
        std::lock_guard lock(mutex);
        state_steps.push_back(s.step());
      },
      keep_all);
  dds::Reader<msg::RangeScan> scans(participant, topics::kRangeScan,
                                    [&](const msg::RangeScan& s, const dds::SampleMeta&) {
                                      std::lock_guard lock(mutex);
                                      scan_steps.push_back(s.step());
                                      EXPECT_EQ(s.ranges_m().size(), 8u);
                                    });
  dds::Reader<msg::Clock> clock(participant, topics::kClock,
                                [&](const msg::Clock& c, const dds::SampleMeta&) {
                                  std::lock_guard lock(mutex);
                                  clock_steps.push_back(c.step());
                                  last_clock_running = c.running();
                                });
  dds::Reader<msg::DriveCommand> cmds(
      participant, topics::kDriveCommand,
      [&](const msg::DriveCommand& c, const dds::SampleMeta&) {
        std::lock_guard lock(mutex);
        cmd_steps.push_back(c.step());
      },
      keep_all);
  std::optional<msg::RobotDescription> description;
  dds::Reader<msg::RobotDescription> descriptions(
      participant, topics::kRobotDescription, [&](const msg::RobotDescription& d, const dds::SampleMeta&) {
        std::lock_guard lock(mutex);
        description = d;
      });
  // Created after every other reader of this participant: a heartbeat heard
  // from the controller shows it had processed their announcements before
  // it sent it, so its drive command writer had matched `cmds` on its side
  // (the same argument as fzm-logger's --await-heartbeats, docs/logger.md).
  std::set<std::string> heard;  // guarded by mutex
  dds::Reader<msg::Heartbeat> heartbeats(participant, topics::kHeartbeat,
                                         [&](const msg::Heartbeat& h, const dds::SampleMeta&) {
                                           std::lock_guard lock(mutex);
                                           heard.insert(h.name().to_string());
                                         });
  testing::ProcessGroup procs(domain.id());
  // Two readers of the states: the controller and this test. fzm-sim
  // starts once both ends of the controller's command writer's match with
  // `cmds` are made, or commands of a run lasting milliseconds can go
  // unseen (6 of 20 tries once, on a loaded machine).
  auto commands_matched = [&] {
    EXPECT_TRUE(cmds.wait_for_matched(1, 30s)) << "the controller's drive command writer";
    EXPECT_TRUE(testing::wait_until(
        [&] {
          std::lock_guard lock(mutex);
          return heard.count("fzm-test-controller") > 0;
        },
        30s))
        << "no heartbeat from the controller";
  };
  const auto run = run_sim(procs, kData / "hall_goal.yaml", {"--mode", "goal"}, {"--min-subscribers", "2"},
                           60s, commands_matched);
  EXPECT_EQ(run.status.code, 0) << run.status.describe();
  EXPECT_EQ(run.summary.end, EndReason::kGoalsMet);
  EXPECT_TRUE(run.summary.goals_met);
  EXPECT_EQ(run.summary.collisions, 0u);
  EXPECT_EQ(run.summary.lockstep_timeouts, 0u);
  ASSERT_EQ(run.summary.robots.size(), 1u);
  EXPECT_NEAR(run.summary.robots[0].path_length_m, 1.9, 0.15);
  EXPECT_GT(run.summary.steps, 50u);
  EXPECT_LT(run.summary.steps, 400u);
  std::this_thread::sleep_for(300ms);
  std::lock_guard lock(mutex);
  // States arrive in step order up to the final step. (The stream's QoS is
  // KEEP_LAST 1: a reader that joined late or lagged may miss samples, so
  // completeness is shown by the controller's side: no lockstep timeouts.)
  ASSERT_FALSE(state_steps.empty());
  EXPECT_EQ(state_steps.front(), 0u);
  EXPECT_TRUE(std::is_sorted(state_steps.begin(), state_steps.end()));
  EXPECT_EQ(state_steps.back(), run.summary.steps);
  EXPECT_TRUE(std::is_sorted(scan_steps.begin(), scan_steps.end()));
  EXPECT_FALSE(last_clock_running);
  ASSERT_FALSE(clock_steps.empty());
  EXPECT_EQ(clock_steps.back(), run.summary.steps);
  // Commands answer the steps in order, and the last answered step is the
  // one before the end.
  ASSERT_FALSE(cmd_steps.empty());
  EXPECT_TRUE(std::is_sorted(cmd_steps.begin(), cmd_steps.end()));
  EXPECT_GE(cmd_steps.back(), run.summary.steps - 1);
  // The robot's description, as the world file gives it (ring radius: the footprint's).
  ASSERT_TRUE(description.has_value());
  EXPECT_EQ(description->kind(), msg::ROBOT_MOBILE);
  EXPECT_EQ(description->id(), "r1");
  EXPECT_DOUBLE_EQ(description->mobile().footprint_radius_m(), 0.3);
  EXPECT_DOUBLE_EQ(description->mobile().max_speed_mps(), 0.5);
  EXPECT_DOUBLE_EQ(description->mobile().max_accel_mps2(), 1.0);
  EXPECT_EQ(description->mobile().sensors().beam_count(), 8u);
  EXPECT_DOUBLE_EQ(description->mobile().sensors().max_range_m(), 6.0);
  EXPECT_DOUBLE_EQ(description->mobile().sensors().ring_radius_m(), 0.3);
  EXPECT_TRUE(description->arm().link_length_m().empty());
}

TEST(SimNode, StepLimitAndCollisionEvents) {
  testing::DomainLease domain;
  dds::Participant participant({.domain_id = domain.id(), .name = "test"});
  std::mutex mutex;
  std::vector<msg::CollisionEvent> events;
  dds::Reader<msg::CollisionEvent> collisions(participant, topics::kCollision,
                                              [&](const msg::CollisionEvent& e, const dds::SampleMeta&) {
                                                std::lock_guard lock(mutex);
                                                events.push_back(e);
                                              });
  // fzm-sim waits for this reader too (--min-subscribers 2), so the test has
  // matched the simulator before its run of about a second begins: the
  // collision events are kept for late joiners only while fzm-sim lives.
  dds::Reader<msg::MobileState> states(participant, topics::kMobileState,
                                       [](const msg::MobileState&, const dds::SampleMeta&) {});
  testing::ProcessGroup procs(domain.id());
  // 0.05 m/s more each step up to 0.5 m/s: the 1.15 m gap closes in < 100 steps.
  const auto run =
      run_sim(procs, kData / "hall_wall.yaml", {"--delta-speed", "0.05"}, {"--min-subscribers", "2"});
  EXPECT_EQ(run.status.code, 3) << run.status.describe();
  EXPECT_EQ(run.summary.end, EndReason::kStepLimit);
  EXPECT_EQ(run.summary.steps, 100u);
  EXPECT_EQ(run.summary.collisions, 1u);
  ASSERT_TRUE(testing::wait_until(
      [&] {
        std::lock_guard lock(mutex);
        return !events.empty();
      },
      5s));
  std::lock_guard lock(mutex);
  EXPECT_EQ(events[0].body_a(), "robot/r1");
  EXPECT_EQ(events[0].body_b(), "wall/east");
  EXPECT_NEAR(events[0].position().x_m(), 1.45, 0.05);
  EXPECT_EQ(events[0].total_count(), 1u);
}

TEST(SimNode, RefusedCommandsAreCounted) {
  testing::DomainLease domain;
  testing::ProcessGroup procs(domain.id());
  const auto run = run_sim(procs, kData / "hall_wall.yaml", {"--delta-speed", "0.01", "--bad-at", "5"},
                           {"--step-limit", "20"});
  EXPECT_EQ(run.status.code, 3) << run.status.describe();
  EXPECT_EQ(run.summary.refused_commands, 1u);
  ASSERT_EQ(run.summary.robots.size(), 1u);
  EXPECT_EQ(run.summary.robots[0].refused_commands, 1u);
}

TEST(SimNode, SilentControllerTimesOut) {
  testing::DomainLease domain;
  // The barrier's timeouts also time the robot's command out (docs/sim.md,
  // "Safe stop": in lockstep the protocol's own rule): emergency braking,
  // reported on fzm/system/safety_event.
  dds::Participant participant({.domain_id = domain.id(), .name = "test"});
  std::mutex mutex;
  std::vector<msg::SafetyEvent> events;
  dds::Reader<msg::SafetyEvent> safety(participant, topics::kSafetyEvent,
                                       [&](const msg::SafetyEvent& e, const dds::SampleMeta&) {
                                         std::lock_guard lock(mutex);
                                         events.push_back(e);
                                       });
  testing::ProcessGroup procs(domain.id());
  const auto start = std::chrono::steady_clock::now();
  const auto run = run_sim(procs, kData / "hall_wall.yaml", {"--delta-speed", "0.01", "--silent-from", "10"},
                           {"--step-timeout", "0.2"});
  EXPECT_EQ(run.status.code, 6) << run.status.describe();
  EXPECT_EQ(run.summary.end, EndReason::kControllersSilent);
  EXPECT_EQ(run.summary.steps, 10u + 25u - 1u);  // 25 timeouts in a row: the last one ends the run
  EXPECT_EQ(run.summary.lockstep_timeouts, 25u);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 30s);
  ASSERT_TRUE(testing::wait_until(
      [&] {
        std::lock_guard lock(mutex);
        return events.size() >= 2;
      },
      5s));
  std::lock_guard lock(mutex);
  EXPECT_EQ(events[0].source().to_string(), "fzm-sim");
  EXPECT_EQ(events[0].subject().to_string(), "robot/r1");
  EXPECT_EQ(events[0].kind(), msg::SAFETY_COMMAND_TIMEOUT);
  EXPECT_EQ(events[0].reason().to_string(), "lockstep step timed out without its command");
  EXPECT_EQ(events[0].step(), 11u);  // step 10 timed out; step 11's state shows it
  EXPECT_NEAR(events[0].speed(), 0.1, 1e-9);
  // 0.1 m/s, 2.5 m/s^2, dt 0.05: at rest within that one step.
  EXPECT_EQ(events[1].kind(), msg::SAFETY_AT_REST);
  EXPECT_EQ(events[1].step(), 11u);
}

TEST(SimNode, NoControllerEndsAfterTheStartupTimeout) {
  testing::DomainLease domain;
  testing::ProcessGroup procs(domain.id());
  // The scenario waits for a controller that never comes: 1 s startup timeout.
  const auto scenario = temp_file("no_controller.yaml");
  std::string text = read(kData / "hall_wall.yaml");
  const std::string clock = "clock: {dt_s: 0.05, step_timeout_s: 5}";
  text.replace(text.find(clock), clock.size(),
               "clock: {dt_s: 0.05, step_timeout_s: 5, startup_timeout_s: 1}");
  {
    std::ofstream out(scenario);
    out << text;
  }
  const auto run = run_sim(procs, scenario, {});
  EXPECT_EQ(run.status.code, 6) << run.status.describe();
  EXPECT_EQ(run.summary.steps, 0u);
}

// --await-logger (fzm run --record): step 0 waits until the named logger
// says ready and every writer of fzm-sim on a topic it records has matched
// a reader of the logger's participant. This participant plays the logger.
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
  auto& sim =
      procs.start("sim", testing::command_for("fzm-sim", {"--scenario", (kData / "hall_wall.yaml").string(),
                                                          "--summary", summary.string(), "--step-limit", "20",
                                                          "--await-logger", "fake", "--log-level", "warn"}));
  ASSERT_TRUE(clock.wait_for_matched(1, 30s));
  ASSERT_TRUE(state.wait_for_matched(1, 30s));
  // Not ready yet (and another logger's readiness is not this one's).
  status("other", true, {"fzm/sim/clock"});
  status("fake", false, {"fzm/sim/clock", "fzm/mobile/state"});
  EXPECT_FALSE(stepped(1500ms)) << "stepped before the logger was ready";
  // Ready, but it records fzm/arm/state and has no reader of it yet: fzm-sim's
  // writer of that topic has not matched the logger.
  status("fake", true, {"fzm/sim/clock", "fzm/mobile/state", "fzm/arm/state"});
  EXPECT_FALSE(stepped(1500ms)) << "stepped before its arm state writer matched the logger";
  dds::Reader<msg::ArmState> arm_state(participant, topics::kArmState);
  EXPECT_TRUE(stepped(30s));
  const auto end = sim.wait_for(60s);
  ASSERT_TRUE(end.has_value());
  EXPECT_EQ(end->code, 3) << end->describe();  // the step limit
  std::lock_guard lock(mutex);
  ASSERT_FALSE(clock_steps.empty());
  EXPECT_EQ(clock_steps.front(), 0U);
}

TEST(SimNode, BadScenarioIsAConfigurationError) {
  testing::DomainLease domain;
  testing::ProcessGroup procs(domain.id());
  const auto scenario = temp_file("bad.yaml");
  {
    std::ofstream out(scenario);
    out << "world:\n  robots:\n    - {id: r1, start: {x: 0, y: 0}, wheels: 3}\n";
  }
  auto& sim = procs.start("sim", testing::command_for("fzm-sim", {"--scenario", scenario.string()}), {},
                          process::Output::kPipe);
  const auto status = sim.wait_for(20s);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->code, 2);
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

TEST(SimNode, WorldCommandsChangeTheWorldAndSigtermInterrupts) {
  testing::DomainLease domain;
  dds::Participant participant({.domain_id = domain.id(), .name = "test"});
  dds::Writer<msg::WorldCommand> commands(participant, topics::kWorldCommand);
  std::mutex mutex;
  bool door_closed = false, crate = false;
  dds::Reader<msg::WorldObstacles> world(participant, topics::kWorld,
                                         [&](const msg::WorldObstacles& w, const dds::SampleMeta&) {
                                           std::lock_guard lock(mutex);
                                           for (const auto& g : w.gateways())
                                             door_closed |= g.id() == "D" && !g.open();
                                           for (const auto& o : w.obstacles())
                                             crate |= o.id() == "obstacle/crate";
                                         });
  testing::ProcessGroup procs(domain.id());
  // The robot stands still (fixed zero command) for as long as the test needs.
  procs.start("controller", testing::command_for("fzm-test-controller", {"--log-level", "warn"}));
  const auto summary = temp_file("world-summary.json");
  auto& sim = procs.start(
      "sim",
      testing::command_for("fzm-sim", {"--scenario", (kData / "hall_goal.yaml").string(), "--step-limit",
                                       "1000000", "--summary", summary.string(), "--log-level", "warn"}));
  ASSERT_TRUE(commands.wait_for_matched(1, 20s));
  msg::WorldCommand close;
  close.command_id(1);
  close.kind(msg::WORLD_CLOSE_GATEWAY);
  close.target_id("D");
  commands.write(close);
  msg::WorldCommand add;
  add.command_id(2);
  add.kind(msg::WORLD_ADD_OBSTACLE);
  add.body().id("crate");
  add.body().shape(msg::SHAPE_BOX);
  add.body().size_x_m(0.4);
  add.body().size_y_m(0.4);
  add.body().height_m(0.5);
  add.body().pose().x_m(3.0);
  add.body().pose().y_m(1.0);
  commands.write(add);
  EXPECT_TRUE(testing::wait_until(
      [&] {
        std::lock_guard lock(mutex);
        return door_closed && crate;
      },
      20s));
  sim.signal_group(SIGTERM);
  const auto status = sim.wait_for(20s);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->code, 5) << status->describe();
  EXPECT_EQ(summary_from_json(read(summary)).end, EndReason::kInterrupted);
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
