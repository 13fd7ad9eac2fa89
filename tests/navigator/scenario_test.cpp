// The experiments of §5.2 as multi-process runs in lockstep: fzm-sim runs
// each Robuter III scenario, fzm-navigator drives, and this test watches
// fzm/mobile/state and fzm/nav/status. Each of the four scenarios in both
// modes of Fig. 9 — steering only at constant speed (a) and steering +
// velocity (b) — must reach its goal with no collision and at least
// kMinClearance_m between the robot and anything (ground truth from the
// scenario's geometry). The U trap: the plain navigator is caught and says
// so (stuck); with escape on it gets out and arrives.
// The same four scenarios in both modes with the `chapter` configuration
// (config/navigator_chapter.yaml: every addition off, docs/navigator.md
// "Two configurations"): each case asserts what that navigator does, which is
// deterministic in lockstep — most fail, and the case says how and why.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <ostream>
#include <set>
#include <sstream>

#include "fzm/dds/participant.hpp"
#include "fzm/navigator/simloop.hpp"
#include "fzm/sim/loader.hpp"
#include "fzm/sim/summary.hpp"
#include "fzm/testing/harness.hpp"

namespace fzm::navigator {
namespace {

using namespace std::chrono_literals;
namespace msg = fzm::msg;
namespace topics = fzm::dds::topics;
using fzm::testing::command_for;

constexpr double kMinClearance_m = 0.25;

// What the chapter's configuration does in a scenario.
enum class Outcome {
  kArrives,   // goal met, no collision, clearance >= kMinClearance_m
  kCollides,  // goal met, but through at least one collision
  kHalts,     // halted short of the goal (NAV_STUCK), no collision, until the step limit
};

struct Case {
  std::string name;  // gtest name
  std::string scenario;
  std::string speed_mode;
  std::string escape;  // fzm-navigator --escape: off, on, or a behaviour id
  bool expect_arrival;
  std::uint64_t step_limit;             // 0: the scenario's
  std::string config = "shipped";       // shipped: fzm-navigator's default file; chapter
  Outcome outcome = Outcome::kArrives;  // chapter cases
  const char* why = "";                 // chapter cases that fail: the reason
};

// Test lists (and ctest's names) show the case, not its bytes.
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.scenario << ", " << c.speed_mode << ", escape " << c.escape << ", " << c.config;
}

struct Observed {
  std::mutex m;
  double min_clearance = std::numeric_limits<double>::infinity();
  std::size_t states = 0;
  std::set<int> nav_states;
};

struct RunOutcome {
  sim::Summary summary;
  double min_clearance;
  std::size_t states;
  std::set<int> nav_states;
  int sim_exit;
};

RunOutcome run_case(const Case& c) {
  const std::string path = std::string(FZM_SOURCE_DIR) + "/scenarios/robuter/" + c.scenario;
  const simloop::ClearanceOracle oracle(sim::load_scenario_file(path));
  fzm::testing::DomainLease domain;
  const std::string summary_file =
      (std::filesystem::temp_directory_path() / ("fzm-nav-" + c.name + "-" + domain.str() + ".json"))
          .string();
  std::filesystem::remove(summary_file);
  Observed seen;
  dds::Participant participant({.domain_id = domain.id(), .name = "navigator-scenario-test"});
  dds::Reader<msg::MobileState> states(participant, topics::kMobileState,
                                       [&](const msg::MobileState& s, const dds::SampleMeta&) {
                                         const double cl = oracle(s.robot_id().to_string(),
                                                                  {s.pose().x_m(), s.pose().y_m()},
                                                                  static_cast<double>(s.stamp_ns()) * 1e-9);
                                         std::lock_guard lock(seen.m);
                                         seen.min_clearance = std::min(seen.min_clearance, cl);
                                         ++seen.states;
                                       },
                                       {.depth = 1000});
  dds::Reader<msg::NavigationStatus> status(participant, topics::kNavStatus,
                                            [&](const msg::NavigationStatus& s, const dds::SampleMeta&) {
                                              std::lock_guard lock(seen.m);
                                              seen.nav_states.insert(static_cast<int>(s.state()));
                                            },
                                            {.depth = 1000});
  fzm::testing::ProcessGroup procs(domain.id());
  std::vector<std::string> nav_args{"--speed-mode",        c.speed_mode,  "--escape", c.escape,
                                    "--exit-on-clock-end", "--log-level", "warn"};
  if (c.config == "chapter") {
    nav_args.push_back("--params");
    nav_args.push_back(std::string(FZM_SOURCE_DIR) + "/config/navigator_chapter.yaml");
  }
  procs.start("navigator", command_for("fzm-navigator", nav_args));
  std::vector<std::string> sim_args{"--scenario",        path, "--summary",   summary_file,
                                    "--min-subscribers", "2",  "--log-level", "warn"};
  if (c.step_limit) {
    sim_args.push_back("--step-limit");
    sim_args.push_back(std::to_string(c.step_limit));
  }
  auto& simulator = procs.start("sim", command_for("fzm-sim", sim_args));
  const auto ended = simulator.wait_for(400s);
  RunOutcome out{};
  out.sim_exit = ended ? ended->shell_code() : -1;
  std::ifstream in(summary_file);
  std::stringstream text;
  text << in.rdbuf();
  if (!text.str().empty()) out.summary = sim::summary_from_json(text.str());
  std::lock_guard lock(seen.m);
  out.min_clearance = seen.min_clearance;
  out.states = seen.states;
  out.nav_states = seen.nav_states;
  std::filesystem::remove(summary_file);
  return out;
}

class NavScenario : public ::testing::TestWithParam<Case> {};

TEST_P(NavScenario, Runs) {
  const Case& c = GetParam();
  const RunOutcome r = run_case(c);
  ASSERT_FALSE(r.summary.scenario.empty()) << "no summary from fzm-sim (exit " << r.sim_exit << ")";
  EXPECT_EQ(r.summary.collisions, 0u);
  EXPECT_EQ(r.summary.lockstep_timeouts, 0u);
  EXPECT_EQ(r.summary.refused_commands, 0u);
  EXPECT_GT(r.states, 0u);
  EXPECT_GE(r.min_clearance, kMinClearance_m);
  if (c.expect_arrival) {
    EXPECT_TRUE(r.summary.goals_met);
    EXPECT_EQ(r.summary.end, sim::EndReason::kGoalsMet) << sim::to_string(r.summary.end);
  } else {
    EXPECT_FALSE(r.summary.goals_met);
    EXPECT_EQ(r.summary.end, sim::EndReason::kStepLimit) << sim::to_string(r.summary.end);
  }
  if (c.escape != "off" && !c.expect_arrival) ADD_FAILURE() << "escape cases are expected to arrive";
  std::printf("[ scenario ] %s: end %s, %llu steps, %.2f s simulated, min clearance %.3f m\n", c.name.c_str(),
              sim::to_string(r.summary.end), static_cast<unsigned long long>(r.summary.steps),
              r.summary.sim_time_s, r.min_clearance);
}

INSTANTIATE_TEST_SUITE_P(
    Section52, NavScenario,
    ::testing::Values(Case{"a_steering_only", "local_a.yaml", "steering_only", "off", true, 0},
                      Case{"a_steering_velocity", "local_a.yaml", "steering_velocity", "off", true, 0},
                      Case{"b_steering_only", "local_b.yaml", "steering_only", "off", true, 0},
                      Case{"b_steering_velocity", "local_b.yaml", "steering_velocity", "off", true, 0},
                      Case{"c_steering_only", "local_c.yaml", "steering_only", "off", true, 0},
                      Case{"c_steering_velocity", "local_c.yaml", "steering_velocity", "off", true, 0},
                      Case{"d_steering_only", "local_d.yaml", "steering_only", "off", true, 0},
                      Case{"d_steering_velocity", "local_d.yaml", "steering_velocity", "off", true, 0}),
    [](const auto& param_info) { return param_info.param.name; });

// The chapter's navigator (config/navigator_chapter.yaml), same scenarios,
// same modes. Measured in process first (fzm-nav-run, to the scenarios' 6000
// steps; the lockstep runs are deterministic and give the same steps). The
// reasons were found by turning each addition on alone and in combinations
// (docs/navigator.md, "Two configurations"). Halting cases stop at 1200
// steps (60 s simulated, three times the shipped navigator's time): in
// process they stay halted to step 6000.
class NavScenarioChapter : public ::testing::TestWithParam<Case> {};

TEST_P(NavScenarioChapter, Runs) {
  const Case& c = GetParam();
  if (std::getenv("FZM_NAVIGATOR_BIN") != nullptr) {
    GTEST_SKIP() << "the chapter configuration is fzm-navigator's parameter file; a replacement has its own";
  }
  const RunOutcome r = run_case(c);
  ASSERT_FALSE(r.summary.scenario.empty()) << "no summary from fzm-sim (exit " << r.sim_exit << ")";
  EXPECT_EQ(r.summary.lockstep_timeouts, 0u);
  EXPECT_EQ(r.summary.refused_commands, 0u);
  EXPECT_GT(r.states, 0u);
  switch (c.outcome) {
    case Outcome::kArrives:
      EXPECT_TRUE(r.summary.goals_met);
      EXPECT_EQ(r.summary.collisions, 0u);
      EXPECT_GE(r.min_clearance, kMinClearance_m);
      break;
    case Outcome::kCollides:
      EXPECT_TRUE(r.summary.goals_met) << c.why;
      EXPECT_GE(r.summary.collisions, 1u) << c.why;
      EXPECT_LE(r.min_clearance, 0.0) << c.why;
      break;
    case Outcome::kHalts:
      EXPECT_FALSE(r.summary.goals_met) << c.why;
      EXPECT_EQ(r.summary.end, sim::EndReason::kStepLimit) << sim::to_string(r.summary.end);
      EXPECT_EQ(r.nav_states.count(msg::NAV_STUCK), 1u) << c.why;
      EXPECT_EQ(r.summary.collisions, 0u);
      EXPECT_GE(r.min_clearance, kMinClearance_m);
      break;
  }
  std::printf("[ chapter ] %s: end %s, %llu steps, %u collision(s), min clearance %.3f m%s%s\n",
              c.name.c_str(), sim::to_string(r.summary.end), static_cast<unsigned long long>(r.summary.steps),
              r.summary.collisions, r.min_clearance, *c.why ? " — " : "", c.why);
}

// Why (measured with fzm-nav-run and one addition at a time):
constexpr const char* kDithers =
    "no turn commitment: in front of the obstacle the forward slice's sign flips between theta sets every "
    "step, and at a constant 0.3 m/s nothing brakes; commitment alone avoids the collision";
constexpr const char* kHalts =
    "Table 3 brakes to a halt near an obstacle (d: the nearest reading anywhere on the ring, as measured) "
    "and no rule "
    "starts a halted robot; offset + commitment + the frontal sector together get through, no one of them "
    "alone";
constexpr const char* kRammed =
    "halted in the crosser's lane (Table 3 brakes for it, from the side) and the scripted crosser runs into "
    "the halted robot; the frontal sector alone avoids it";

INSTANTIATE_TEST_SUITE_P(Section52Chapter, NavScenarioChapter,
                         ::testing::Values(Case{"a_steering_only", "local_a.yaml", "steering_only", "off",
                                                true, 0, "chapter", Outcome::kCollides, kDithers},
                                           Case{"a_steering_velocity", "local_a.yaml", "steering_velocity",
                                                "off", false, 1200, "chapter", Outcome::kHalts, kHalts},
                                           Case{"b_steering_only", "local_b.yaml", "steering_only", "off",
                                                true, 0, "chapter", Outcome::kCollides, kDithers},
                                           Case{"b_steering_velocity", "local_b.yaml", "steering_velocity",
                                                "off", false, 1200, "chapter", Outcome::kHalts, kHalts},
                                           // Collided on the unicycle (90 deg/s); the omni platform at
                                           // 0.3 m/s turns up to 0.167 rad a step and clears the posts
                                           // (0.268 m measured, issue 18 item 4).
                                           Case{"c_steering_only", "local_c.yaml", "steering_only", "off",
                                                true, 0, "chapter", Outcome::kArrives},
                                           Case{"c_steering_velocity", "local_c.yaml", "steering_velocity",
                                                "off", false, 1200, "chapter", Outcome::kHalts, kHalts},
                                           Case{"d_steering_only", "local_d.yaml", "steering_only", "off",
                                                true, 0, "chapter", Outcome::kArrives},
                                           Case{"d_steering_velocity", "local_d.yaml", "steering_velocity",
                                                "off", true, 0, "chapter", Outcome::kCollides, kRammed}),
                         [](const auto& param_info) { return param_info.param.name; });

// The trap: without escape the navigator stays caught for 2 simulated
// minutes and reports stuck; with either escape (the shipped "plan", and
// "wall_follow") it reports escaping and arrives.
class NavTrap : public ::testing::TestWithParam<Case> {};

TEST_P(NavTrap, Runs) {
  const Case& c = GetParam();
  const RunOutcome r = run_case(c);
  ASSERT_FALSE(r.summary.scenario.empty()) << "no summary from fzm-sim (exit " << r.sim_exit << ")";
  EXPECT_EQ(r.summary.collisions, 0u);
  EXPECT_EQ(r.summary.lockstep_timeouts, 0u);
  EXPECT_GE(r.min_clearance, kMinClearance_m);
  EXPECT_EQ(r.summary.goals_met, c.expect_arrival);
  if (c.escape == "off") {
    EXPECT_EQ(r.nav_states.count(msg::NAV_STUCK), 1u);
    EXPECT_EQ(r.nav_states.count(msg::NAV_ESCAPING), 0u);
  } else {
    EXPECT_EQ(r.nav_states.count(msg::NAV_ESCAPING), 1u);
  }
  std::printf("[ trap ] %s: end %s, %llu steps, min clearance %.3f m\n", c.name.c_str(),
              sim::to_string(r.summary.end), static_cast<unsigned long long>(r.summary.steps),
              r.min_clearance);
}

INSTANTIATE_TEST_SUITE_P(
    UTrap, NavTrap,
    ::testing::Values(Case{"plain_is_caught", "trap_u.yaml", "steering_velocity", "off", false, 2400},
                      Case{"plan_escape_gets_out", "trap_u.yaml", "steering_velocity", "plan", true, 0},
                      Case{"wall_follow_gets_out", "trap_u.yaml", "steering_velocity", "wall_follow", true,
                           0}),
    [](const auto& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace fzm::navigator
