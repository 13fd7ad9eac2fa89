// Chapter §5.1 in lockstep over DDS: fzm-sim + fzm-arm + this test (which
// records the topics). Each run must meet its goal within the scenario's
// tolerance (2 degrees), with no collision event and no link ever closer
// than kClearance_m to an obstacle (LinkProximity, every step received).
// FZM_SIM_BIN / FZM_ARM_BIN may name replacement components. Figures of
// each run are written to <build>/figures/arm/.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <ostream>
#include <string>
#include <string_view>

#include "fzm/arm/recorder.hpp"
#include "fzm/dds/participant.hpp"
#include "fzm/dds/topics.hpp"
#include "fzm/figures/arm.hpp"
#include "fzm/msg/system.h"
#include "fzm/sim/loader.hpp"
#include "fzm/testing/harness.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using fzm::testing::command_for;

constexpr double kClearance_m = 0.03;  // one link radius
constexpr const char* kRecorderName = "arm-scenario-test";

struct Outcome {
  YAML::Node summary;
  fzm::arm::ArmRun arm;
  double wall_s = 0.0;
  std::string figure;
};

fs::path scenario_path(const std::string& name) {
  return fs::path(FZM_SOURCE_DIR) / "scenarios" / "arm" / (name + ".yaml");
}

Outcome run(const std::string& name, const std::vector<std::string>& arm_args, const std::string& tag) {
  Outcome out;
  const fs::path scenario = scenario_path(name);
  const fs::path dir = fs::path(FZM_BINARY_DIR) / "figures" / "arm";
  fs::create_directories(dir);

  fzm::testing::DomainLease domain;
  // One summary per run: the same scenario runs in two tests (ArmScenario,
  // ArmPropagation), which ctest may run at the same time.
  const fs::path summary = dir / (name + tag + "-" + domain.str() + ".json");
  fs::remove(summary);
  fzm::testing::ProcessGroup procs(domain.id());
  fzm::dds::Participant participant({.domain_id = domain.id(), .name = "arm-scenario-test"});
  fzm::arm::RunRecorder recorder(participant);
  // Created after the recorder's readers: a heartbeat heard from fzm-arm
  // shows it had processed their announcements before it sent it, so its
  // status writer had matched the recorder's reader on its side (the
  // argument of fzm-logger's --await-heartbeats, docs/logger.md). Without
  // this wait a run of a few hundred milliseconds could end before that
  // match, and the recorder see none of the arm's answers (its last, keep-
  // last-1 status only: 1 failure in a suite run).
  std::mutex heard_mutex;
  bool heard = false;
  fzm::dds::Reader<fzm::msg::Heartbeat> heartbeats(
      participant, fzm::dds::topics::kHeartbeat,
      [&](const fzm::msg::Heartbeat& h, const fzm::dds::SampleMeta&) {
        std::lock_guard lock(heard_mutex);
        heard = heard || h.name().to_string().rfind("fzm-arm", 0) == 0;
      });
  procs.start("arm", command_for("fzm-arm", arm_args));
  EXPECT_TRUE(recorder.wait_for_arm_status(30s)) << "fzm-arm's status writer";
  EXPECT_TRUE(fzm::testing::wait_until(
      [&] {
        std::lock_guard lock(heard_mutex);
        return heard;
      },
      30s))
      << "no heartbeat from fzm-arm";
  // The simulator waits for fzm-arm and this recorder before step 0 — for
  // the recorder as for fzm-logger (--await-logger: both ends of each
  // match, docs/logger.md): once the recorder's readers have matched the
  // simulator's writers, this test says so on fzm/logger/status, and
  // fzm-sim starts when its writers have matched them too.
  auto& sim = procs.start(
      "sim", command_for("fzm-sim", {"--scenario", scenario.string(), "--summary", summary.string(),
                                     "--min-subscribers", "2", "--await-logger", kRecorderName}));
  EXPECT_TRUE(recorder.wait_for_matched(30s)) << "the recorder's readers of fzm-sim's topics";
  fzm::dds::Writer<fzm::msg::LoggerStatus> ready_writer(participant, fzm::dds::topics::kLoggerStatus);
  fzm::msg::LoggerStatus ready;
  ready.name(kRecorderName);
  ready.ready(true);
  for (const std::string_view topic :
       {fzm::dds::topics::kArmState.spec.name, fzm::dds::topics::kLinkProximity.spec.name,
        fzm::dds::topics::kWorld.spec.name, fzm::dds::topics::kCollision.spec.name}) {
    fzm::msg::LoggerTopicCount t;
    t.topic(std::string(topic));
    t.writers(1);
    ready.topics().push_back(t);
  }
  ready_writer.write(ready);
  const auto t0 = std::chrono::steady_clock::now();
  const auto status = sim.wait_for(180s);
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(status.has_value()) << "fzm-sim did not end";
  if (!status || !fs::exists(summary)) return out;
  out.summary = YAML::LoadFile(summary.string());
  fs::remove(summary);
  // The last samples may still be in flight.
  const auto steps = out.summary["steps"].as<std::uint64_t>();
  fzm::testing::wait_until(
      [&] {
        const fzm::arm::ArmRun r = recorder.arm("adept");
        return r.frames.size() >= steps && r.proximity_samples >= steps && r.last_answer &&
               r.last_answer->step() + 1 >= steps;
      },
      5s);
  out.arm = recorder.arm("adept");

  const fzm::sim::Scenario sc = fzm::sim::load_scenario_file(scenario.string());
  const fzm::sim::ArmSpec& spec = sc.world.arms.at(0);
  fzm::figures::ArmGeometry geometry{
      {spec.base.x, spec.base.y}, spec.base.theta, spec.links_m, spec.link_radius_m};
  fzm::figures::ArmScene scene = recorder.scene("adept", geometry, "Adept One, " + name + tag);
  char caption[200];
  std::snprintf(caption, sizeof caption, "%s after %llu steps, %u collision(s), min clearance %.3f m",
                out.summary["end_reason"].as<std::string>().c_str(), static_cast<unsigned long long>(steps),
                out.summary["collisions"].as<unsigned>(), out.arm.min_clearance_m);
  scene.caption = caption;
  out.figure = (dir / (name + tag + ".png")).string();
  fzm::figures::write_png(scene, out.figure);
  std::printf(
      "%s%s: %s, %llu steps in %.2f s wall (%.0f steps/s incl. start-up), min clearance %.4f m, figure %s\n",
      name.c_str(), tag.c_str(), out.summary["end_reason"].as<std::string>().c_str(),
      static_cast<unsigned long long>(steps), out.wall_s, static_cast<double>(steps) / out.wall_s,
      out.arm.min_clearance_m, out.figure.c_str());
  return out;
}

class ArmScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(ArmScenario, ReachesTheTargetCollisionFreeWithClearance) {
  const Outcome o = run(GetParam(), {}, "");
  ASSERT_TRUE(o.summary) << "no summary";
  EXPECT_EQ(o.summary["end_reason"].as<std::string>(), "goals_met");
  EXPECT_TRUE(o.summary["goals"][0]["met"].as<bool>());
  EXPECT_LE(o.summary["goals"][0]["distance"].as<double>(), 2.0 * 3.14159265358979 / 180.0);
  EXPECT_EQ(o.summary["collisions"].as<unsigned>(), 0u);
  EXPECT_EQ(o.summary["lockstep_timeouts"].as<unsigned>(), 0u);
  EXPECT_EQ(o.arm.collisions, 0u);
  const auto steps = o.summary["steps"].as<std::uint64_t>();
  // Every step's proximity was seen, so the clearance is the run's.
  EXPECT_GE(o.arm.proximity_samples, steps) << "frames " << o.arm.frames.size();
  EXPECT_GE(o.arm.min_clearance_m, kClearance_m)
      << "link " << o.arm.min_clearance_link << " at step " << o.arm.min_clearance_step;
  // The answer to the last step; fzm-arm sends a stop once the simulator has
  // ended and its inputs are silent, which may arrive before the wait ends.
  ASSERT_TRUE(o.arm.last_answer);
  EXPECT_EQ(o.arm.last_answer->state(), fzm::msg::ARM_ARRIVED)
      << "last answer, of step " << o.arm.last_answer->step();
}

INSTANTIATE_TEST_SUITE_P(Fig8, ArmScenario,
                         ::testing::Values("adept_a", "adept_b", "adept_c", "adept_moving"));

// Distal-to-proximal propagation matters: in (a) and (b) only the outer
// links see the posts in time; told nothing about them, links 1 and 2 drive
// the arm into them. With propagation (the default), no contact.
class ArmPropagation : public ::testing::TestWithParam<const char*> {};

TEST_P(ArmPropagation, DisablingItLeadsToACollision) {
  const Outcome off = run(GetParam(), {"--no-propagation"}, "_no_propagation");
  ASSERT_TRUE(off.summary) << "no summary";
  EXPECT_GT(off.summary["collisions"].as<unsigned>(), 0u);
  EXPECT_GT(off.arm.collisions, 0u);
  const Outcome on = run(GetParam(), {}, "");
  ASSERT_TRUE(on.summary) << "no summary";
  EXPECT_EQ(on.summary["collisions"].as<unsigned>(), 0u);
  EXPECT_EQ(on.summary["end_reason"].as<std::string>(), "goals_met");
}

INSTANTIATE_TEST_SUITE_P(Fig8, ArmPropagation, ::testing::Values("adept_a", "adept_b"));

// The §5.1 runs with fzm-arm's proximal units in the chapter's conjunctive
// rule form (`--distal-rules conjunctive`, docs/arm.md "The two distal rule
// forms"). Expected as measured (in process: arm_closed_loop_test's
// ArmClosedLoopForms, same lockstep): all four arrive; (b) touches the fence
// (collisions > 0), the others keep one link radius.
struct ConjunctiveCase {
  const char* scenario;
  bool collides;
};

std::string conjunctive_case_name(const ::testing::TestParamInfo<ConjunctiveCase>& p) {
  return p.param.scenario;
}

void PrintTo(const ConjunctiveCase& c, std::ostream* os) {
  *os << c.scenario << (c.collides ? " (collides)" : "");
}

class ArmScenarioConjunctive : public ::testing::TestWithParam<ConjunctiveCase> {};

TEST_P(ArmScenarioConjunctive, OutcomeAsMeasured) {
  const ConjunctiveCase c = GetParam();
  const Outcome o = run(c.scenario, {"--distal-rules", "conjunctive"}, "_conjunctive");
  ASSERT_TRUE(o.summary) << "no summary";
  EXPECT_EQ(o.summary["end_reason"].as<std::string>(), "goals_met");
  EXPECT_EQ(o.summary["lockstep_timeouts"].as<unsigned>(), 0u);
  const auto steps = o.summary["steps"].as<std::uint64_t>();
  EXPECT_GE(o.arm.proximity_samples, steps);
  if (c.collides) {
    EXPECT_GT(o.summary["collisions"].as<unsigned>(), 0u);
  } else {
    EXPECT_EQ(o.summary["collisions"].as<unsigned>(), 0u);
    EXPECT_GE(o.arm.min_clearance_m, kClearance_m)
        << "link " << o.arm.min_clearance_link << " at step " << o.arm.min_clearance_step;
  }
  ASSERT_TRUE(o.arm.last_answer);
  EXPECT_EQ(o.arm.last_answer->state(), fzm::msg::ARM_ARRIVED);
}

INSTANTIATE_TEST_SUITE_P(Fig8, ArmScenarioConjunctive,
                         ::testing::Values(ConjunctiveCase{"adept_a", false},
                                           ConjunctiveCase{"adept_b", true},
                                           ConjunctiveCase{"adept_c", false},
                                           ConjunctiveCase{"adept_moving", false}),
                         conjunctive_case_name);

// The propagation test in the conjunctive form: off, (a) and (b) collide as
// in the one-input form (every form is Table 1 alone then); on, (a) is
// collision-free and (b) is not (above).
class ArmPropagationConjunctive : public ::testing::TestWithParam<const char*> {};

TEST_P(ArmPropagationConjunctive, DisablingItLeadsToACollision) {
  const Outcome off =
      run(GetParam(), {"--no-propagation", "--distal-rules", "conjunctive"}, "_conjunctive_no_propagation");
  ASSERT_TRUE(off.summary) << "no summary";
  EXPECT_GT(off.summary["collisions"].as<unsigned>(), 0u);
  const Outcome on = run(GetParam(), {"--distal-rules", "conjunctive"}, "_conjunctive_propagation");
  ASSERT_TRUE(on.summary) << "no summary";
  EXPECT_EQ(on.summary["end_reason"].as<std::string>(), "goals_met");
  EXPECT_EQ(on.summary["collisions"].as<unsigned>() > 0, std::string(GetParam()) == "adept_b");
}

INSTANTIATE_TEST_SUITE_P(Fig8, ArmPropagationConjunctive, ::testing::Values("adept_a", "adept_b"));

}  // namespace
