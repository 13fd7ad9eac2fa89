// `fzm run`: every shipped scenario runs with the scripted controller in
// place of its services; the `fzm` binary prints the summary as JSON.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "fzm/cli/run.hpp"
#include "fzm/cli/run_record.hpp"
#include "fzm/dds/catalogue.hpp"
#include "fzm/process/child.hpp"
#include "fzm/sim/loader.hpp"
#include "fzm/sim/summary.hpp"

namespace fzm::sim {
namespace {

using namespace ::fzm::cli;  // `fzm run` (services/cli/run)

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

// What `fzm run --record` makes the logger await is what the catalogue's
// publishers column says each process writes.
TEST(FzmRun, RecordedWritersAreTheCataloguesPublishers) {
  std::map<std::string, std::string> publishers;
  for (const auto& t : dds::all_topic_specs()) publishers[std::string(t.name)] = std::string(t.publishers);
  auto names = [](const std::string& column, const std::string& process) {
    std::istringstream in(column);
    for (std::string entry; std::getline(in, entry, ',');) {
      entry.erase(0, entry.find_first_not_of(' '));
      if (entry == process || entry.rfind(process + " (", 0) == 0) return true;
    }
    return false;
  };
  for (const std::string name : {"sim", "navigator", "arm", "planner", "logger"}) {
    const auto topics = topics_written_by({name, {}});
    EXPECT_FALSE(topics.empty()) << name;
    for (const auto& t : topics) {
      ASSERT_TRUE(publishers.count(t)) << name << " writes " << t << ", which is not in the catalogue";
      EXPECT_TRUE(names(publishers[t], "fzm-" + name))
          << t << ": the catalogue's publishers (" << publishers[t] << ") do not name fzm-" << name;
    }
  }
  // And the other way round, for the processes fzm run starts: an entry of
  // the column is a process, "fzm-planner", or a process with a qualifier,
  // "fzm-planner (geometric level)" ("fzm-planner experiments" are scripts).
  for (const auto& [topic, who] : publishers) {
    for (const std::string name : {"sim", "navigator", "arm", "planner"}) {
      if (!names(who, "fzm-" + name)) continue;
      const auto topics = topics_written_by({name, {}});
      EXPECT_NE(std::find(topics.begin(), topics.end(), topic), topics.end())
          << "the catalogue says fzm-" << name << " writes " << topic;
    }
  }
  EXPECT_TRUE(topics_written_by({"someone-else", {}}).empty());
  const auto geometric = topics_written_by({"planner", {"--map", "m.yaml", "--level", "geometric"}});
  EXPECT_EQ(geometric,
            (std::vector<std::string>{"fzm/sim/step_ack", "fzm/nav/local_goal", "fzm/mission/step_status"}));
  EXPECT_EQ(topics_written_by({"planner", {"--level=topological"}}),
            (std::vector<std::string>{"fzm/sim/step_ack", "fzm/mission/plan", "fzm/mission/status",
                                      "fzm/map/topological"}));
}

TEST(FzmRun, RecordedWritersCountEveryProcessOfTheRun) {
  const auto local = load_scenario_file((kScenarios / "robuter/local_a.yaml").string());
  auto w = recorded_writers(local, {});
  EXPECT_EQ(w["fzm/mobile/state"], 1);
  EXPECT_EQ(w["fzm/mobile/drive_cmd"], 1);
  EXPECT_EQ(w["fzm/nav/status"], 1);
  EXPECT_EQ(w["fzm/nav/local_goal"], 1);
  EXPECT_EQ(w["fzm/logger/status"], 1);
  EXPECT_EQ(w.count("fzm/arm/joint_cmd"), 0U);
  EXPECT_EQ(w.count("fzm/system/heartbeat"), 0U);  // heard, not counted: heartbeat_processes()
  EXPECT_EQ(heartbeat_processes(local, {}), 3);    // sim, logger, navigator
  // A --controller may be any program: only the lockstep commands it must write.
  w = recorded_writers(local, {controller()});
  EXPECT_EQ(w["fzm/mobile/drive_cmd"], 1);
  EXPECT_EQ(w.count("fzm/nav/status"), 0U);
  EXPECT_EQ(heartbeat_processes(local, {controller()}), 2);

  const auto office = load_scenario_file((kScenarios / "office/exp1.yaml").string());
  w = recorded_writers(office, {});
  EXPECT_EQ(w["fzm/nav/local_goal"], 2);  // fzm-sim's scenario goals and the planner's
  EXPECT_EQ(w["fzm/mission/plan"], 1);
  EXPECT_EQ(w["fzm/mobile/drive_cmd"], 1);
  EXPECT_EQ(heartbeat_processes(office, {}), 4);

  const auto arm = load_scenario_file((kScenarios / "arm/adept_a.yaml").string());
  w = recorded_writers(arm, {controller()});
  EXPECT_EQ(w["fzm/arm/joint_cmd"], 1);
  EXPECT_EQ(w.count("fzm/mobile/drive_cmd"), 0U);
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
