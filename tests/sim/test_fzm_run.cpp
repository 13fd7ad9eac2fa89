// `fzm run`: every shipped scenario runs with the scripted controller in
// place of its services; the `fzm` binary prints the summary as JSON.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "fzm/process/child.hpp"
#include "fzm/sim/run.hpp"
#include "fzm/sim/summary.hpp"

namespace fzm::sim {
namespace {

namespace fs = std::filesystem;
const fs::path kScenarios = fs::path(FZM_SOURCE_DIR) / "scenarios";
const fs::path kBin = fs::path(FZM_BINARY_DIR) / "bin";

std::string controller() {
  return (kBin / "fzm-test-controller").string() + " --mode goal --log-level warn";
}

TEST(FzmRun, ResolvesLogicalNamesWithOverrides) {
  EXPECT_EQ(binary_override_variable("test-controller"), "FZM_TEST_CONTROLLER_BIN");
  EXPECT_EQ(binary_override_variable("navigator"), "FZM_NAVIGATOR_BIN");
  ::setenv("FZM_PLANNER_BIN", "/opt/other/planner --flag", 1);
  EXPECT_EQ(resolve_process("planner", kBin.string()),
            (std::vector<std::string>{"/opt/other/planner", "--flag"}));
  ::unsetenv("FZM_PLANNER_BIN");
  EXPECT_EQ(resolve_process("sim", kBin.string()), (std::vector<std::string>{(kBin / "fzm-sim").string()}));
  EXPECT_EQ(resolve_process("no-such-thing", kBin.string()), (std::vector<std::string>{"fzm-no-such-thing"}));
}

TEST(FzmRun, BadScenarioIsExitStatus2) {
  const auto bad = fs::temp_directory_path() / "fzm-run-bad.yaml";
  std::ofstream(bad) << "world: {}\nclock: {dt_s: -1}\n";
  RunOptions o;
  o.scenario = bad.string();
  std::ostringstream out, err;
  EXPECT_EQ(run_scenario(o, out, err), 2);
  EXPECT_NE(err.str().find("clock.dt_s"), std::string::npos) << err.str();
}

class EveryScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryScenario, RunsWithTheScriptedController) {
  RunOptions o;
  o.scenario = GetParam();
  o.json = true;
  o.controllers = {controller()};
  o.step_limit = 60;
  o.timeout_s = 120;
  std::ostringstream out, err;
  const int code = run_scenario(o, out, err);
  EXPECT_TRUE(code == 0 || code == 3) << code << ": " << err.str();
  const auto summary = summary_from_json(out.str());
  EXPECT_EQ(summary.lockstep_timeouts, 0u);
  EXPECT_LE(summary.steps, 60u);
  EXPECT_EQ(summary.state_hash.size(), 16u);
}

std::vector<std::string> scenario_files() {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(kScenarios)) {
    const auto name = e.path().filename().string();
    if (e.path().extension() == ".yaml" && name != "world.yaml" && name != "map.yaml")
      out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

INSTANTIATE_TEST_SUITE_P(Shipped, EveryScenario, ::testing::ValuesIn(scenario_files()), [](const auto& p) {
  auto n = fs::path(p.param).parent_path().filename().string() + "_" + fs::path(p.param).stem().string();
  for (auto& c : n) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return n;
});

// Real-time mode paces steps by the wall clock: the run cannot be faster
// than simulated time (a lower bound only, so a loaded machine still passes).
TEST(FzmRun, RealtimeModeIsPacedByTheWallClock) {
  RunOptions o;
  o.scenario = (kScenarios / "robuter/local_a.yaml").string();
  o.json = true;
  o.realtime = true;
  o.controllers = {controller()};
  o.step_limit = 40;
  o.timeout_s = 120;
  std::ostringstream out, err;
  const int code = run_scenario(o, out, err);
  EXPECT_TRUE(code == 0 || code == 3) << code << ": " << err.str();
  const auto summary = summary_from_json(out.str());
  EXPECT_EQ(summary.mode, "realtime");
  EXPECT_EQ(summary.steps, 40u);
  EXPECT_GT(summary.sim_time_s, 0.0);
  EXPECT_GE(summary.wall_time_s, 0.9 * summary.sim_time_s);
}

TEST(FzmRun, TheFzmBinaryPrintsJson) {
  const auto out_file = fs::temp_directory_path() / ("fzm-run-" + std::to_string(::getpid()) + ".out");
  process::Spec spec;
  spec.argv = {(kBin / "fzm").string(),
               "run",
               (fs::path(FZM_SOURCE_DIR) / "tests/sim/data/hall_goal.yaml").string(),
               "--json",
               "--timeout",
               "60",
               "--controller",
               controller()};
  spec.output = process::Output::kFile;
  spec.output_file = out_file.string();
  auto child = process::Child::spawn(spec);
  const auto status = child.wait_for(std::chrono::seconds(90));
  ASSERT_TRUE(status);
  EXPECT_EQ(status->code, 0) << status->describe();
  std::ifstream in(out_file);
  std::string line, json;
  while (std::getline(in, line)) {
    if (!line.empty() && line.front() == '{') json = line;
  }
  ASSERT_FALSE(json.empty());
  const auto summary = summary_from_json(json);
  EXPECT_EQ(summary.end, EndReason::kGoalsMet);
  EXPECT_TRUE(summary.goals_met);
  EXPECT_EQ(summary.collisions, 0u);
}

}  // namespace
}  // namespace fzm::sim
