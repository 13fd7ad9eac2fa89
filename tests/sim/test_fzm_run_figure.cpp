// `fzm run --figure` and `fzm run --record`: real runs (fzm-sim and the
// scripted controller over DDS in lockstep) whose figure is read back pixel
// by pixel, and whose recording is read back from the logger's database.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>

#include "../figures/png.hpp"
#include "fzm/cli/run.hpp"
#include "fzm/cli/run_figure.hpp"
#include "fzm/figures/mobile.hpp"
#include "fzm/sim/loader.hpp"
#include "fzm/sim/summary.hpp"

namespace fzm::sim {
namespace {

using namespace ::fzm::cli;  // `fzm run` (services/cli/run)

namespace fs = std::filesystem;
using figures::testing::Png;
const fs::path kScenarios = fs::path(FZM_SOURCE_DIR) / "scenarios";
const fs::path kBin = fs::path(FZM_BINARY_DIR) / "bin";

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / ("fzm-run-figure-" + std::to_string(::getpid()) + "-" + name);
}

RunOptions goal_run(const fs::path& scenario, std::uint64_t steps) {
  RunOptions o;
  o.scenario = scenario.string();
  o.json = true;
  o.controllers = {(kBin / "fzm-test-controller").string() + " --mode goal --log-level warn"};
  o.step_limit = steps;
  o.timeout_s = 120;
  return o;
}

// Robuter scenario (a): the scripted controller drives straight at the goal
// along y = 5 from x = 1.5; 120 steps (6 s) take it to about x = 4.7, short
// of the box at 5.4-6.6.
TEST(FzmRunFigure, RobuterRunDrawsThePathWhereTheRobotWent) {
  const auto file = temp("robuter_a.png");
  fs::remove(file);
  RunOptions o = goal_run(kScenarios / "robuter/local_a.yaml", 120);
  o.figure = file.string();
  o.figure_size = "800x640";
  o.figure_region = "-0.5,-0.5,12.5,10.5";
  std::ostringstream out, err;
  const int code = run_scenario(o, out, err);
  ASSERT_EQ(code, 3) << err.str();  // step limit
  const auto summary = summary_from_json(out.str());
  ASSERT_EQ(summary.robots.size(), 1u);
  const double x_end = summary.robots[0].final_pose.x;
  ASSERT_GT(x_end, 3.5);
  ASSERT_LT(x_end, 5.1);

  const Png png(file);
  ASSERT_EQ(png.width(), 800);
  ASSERT_EQ(png.height(), 640);
  figures::MobileOptions mo;
  mo.width_px = 800;
  mo.height_px = 640;
  mo.region = parse_figure_region("-0.5,-0.5,12.5,10.5");
  const figures::Viewport v = figures::viewport(figures::MobileScene{}, mo);
  // On the path: the speed colour, from just past the start marker to just before the end.
  int on_path = 0;
  for (double x = 2.0; x < x_end - 0.1; x += 0.25) {
    const auto p = v.to_pixel({x, 5});
    on_path += png.at(p.x, p.y).coloured() ? 1 : 0;
  }
  const int expected = static_cast<int>((x_end - 0.1 - 2.0) / 0.25);
  EXPECT_GE(on_path, expected) << "path pixels along y = 5";
  // Beyond where the robot got: no path; the box grey; open floor white; the walls dark.
  const auto beyond = v.to_pixel({9, 5}), box = v.to_pixel({6, 5}), floor = v.to_pixel({3, 8}),
             wall = v.to_pixel({6, 0});
  EXPECT_TRUE(png.at(beyond.x, beyond.y).white());
  EXPECT_TRUE(png.at(box.x, box.y).grey());
  EXPECT_TRUE(png.at(floor.x, floor.y).white());
  EXPECT_LT(png.at(wall.x, wall.y).r, 100);
  // The goal's red cross at (10.5, 5).
  const auto goal = v.to_pixel({10.5, 5});
  const auto g = png.at(goal.x, goal.y);
  EXPECT_GT(g.r, 150);
  EXPECT_LT(g.g, 100);
  fs::remove(file);
}

// Arm scenario (a): the scripted controller turns the joints straight at the
// target; the figure shows the arm at intervals (Fig. 8).
TEST(FzmRunFigure, ArmRunDrawsTheArmAtIntervals) {
  const auto file = temp("adept_a.png");
  fs::remove(file);
  RunOptions o = goal_run(kScenarios / "arm/adept_a.yaml", 60);
  o.figure = file.string();
  o.figure_size = "600x600";
  std::ostringstream out, err;
  const int code = run_scenario(o, out, err);
  ASSERT_TRUE(code == 0 || code == 3 || code == 7) << code << ": " << err.str();
  const Png png(file);
  ASSERT_EQ(png.width(), 600);
  ASSERT_EQ(png.height(), 600);
  // Arm poses are blue (light to dark), the start pose green: each covers a
  // few hundred pixels at this size; an empty trajectory would draw none.
  const long blue = png.count([](const auto& c) { return c.b > c.r + 60 && c.b > c.g + 30; });
  const long green = png.count([](const auto& c) { return c.g > c.r + 60 && c.g > c.b + 60; });
  const long ink = png.count([](const auto& c) { return !c.white(); });
  EXPECT_GT(blue, 2000);
  EXPECT_GT(green, 200);
  EXPECT_GT(ink, 5000);
  fs::remove(file);
}

TEST(FzmRunFigure, BadFigureOptionsAreExitStatus2) {
  RunOptions o = goal_run(kScenarios / "robuter/local_a.yaml", 1);
  o.figure = temp("x.png").string();
  o.figure_size = "800";
  std::ostringstream out, err;
  EXPECT_EQ(run_scenario(o, out, err), 2);
  EXPECT_NE(err.str().find("--figure-size"), std::string::npos) << err.str();
  o.figure_size.clear();
  o.figure_region = "0,0,-1,5";
  EXPECT_EQ(run_scenario(o, out, err), 2);
  EXPECT_NE(err.str().find("--figure-region"), std::string::npos) << err.str();
}

TEST(FzmRunFigure, ArmScenariosWriteOneFigurePerArm) {
  Scenario s = load_scenario_file((kScenarios / "arm/adept_a.yaml").string());
  ASSERT_EQ(figure_files(s, "/tmp/f.png"), (std::vector<fs::path>{"/tmp/f.png"}));
  s.world.arms.push_back(s.world.arms.front());
  s.world.arms.back().id = "second";
  EXPECT_EQ(figure_files(s, "/tmp/f.png"), (std::vector<fs::path>{"/tmp/f.png", "/tmp/f_second.png"}));
}

// `--record FILE` starts fzm-logger -o FILE before the sim: every step's
// mobile state is in the database.
// Runs `o` with the logger recording and returns (mobile states stored,
// steps the simulator ran).
std::pair<std::int64_t, std::uint64_t> record_run(RunOptions o, const fs::path& db) {
  fs::remove(db);
  o.record = db.string();
  ::setenv("FZM_LOGGER_BIN", (kBin / "fzm-logger").string().c_str(), 1);
  std::ostringstream out, err;
  const int code = run_scenario(o, out, err);
  ::unsetenv("FZM_LOGGER_BIN");
  EXPECT_EQ(code, 3) << err.str();  // the step limit
  if (code != 3) return {0, 0};
  const auto summary = summary_from_json(out.str());
  sqlite3* raw = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK) << db;
  std::unique_ptr<sqlite3, decltype(&sqlite3_close)> handle(raw, sqlite3_close);
  sqlite3_stmt* st = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(raw,
                               "SELECT count(*) FROM samples s JOIN topics t ON s.topic_id = t.id "
                               "WHERE t.name = 'fzm/mobile/state'",
                               -1, &st, nullptr),
            SQLITE_OK)
      << sqlite3_errmsg(raw);
  std::int64_t states = -1;
  if (sqlite3_step(st) == SQLITE_ROW) states = sqlite3_column_int64(st, 0);
  sqlite3_finalize(st);
  fs::remove(db);
  return {states, summary.steps};
}

TEST(FzmRunRecord, RecordsEveryStepWithTheLogger) {
  if (!fs::exists(kBin / "fzm-logger")) GTEST_SKIP() << "fzm-logger is not built in " << kBin;
  const auto [states, steps] = record_run(goal_run(kScenarios / "robuter/local_a.yaml", 40), temp("run.db"));
  // One per step (the sim may repeat a step while it waits, and sends the final state).
  EXPECT_GE(states, static_cast<std::int64_t>(steps));
  EXPECT_GT(steps, 0u);
}

// Two processes of the scenario (planner and navigator) read the robot's
// state: the simulator must still wait for the logger before step 0.
TEST(FzmRunRecord, RecordsFromStepZeroWhenTwoControllersReadTheState) {
  for (const char* bin : {"fzm-logger", "fzm-navigator", "fzm-planner"}) {
    if (!fs::exists(kBin / bin)) GTEST_SKIP() << bin << " is not built in " << kBin;
  }
  RunOptions o;
  o.scenario = (kScenarios / "office/exp1.yaml").string();
  o.json = true;
  o.step_limit = 60;
  o.timeout_s = 120;
  for (int run = 0; run < 3; ++run) {
    const auto [states, steps] = record_run(o, temp("office-" + std::to_string(run) + ".db"));
    EXPECT_GE(states, static_cast<std::int64_t>(steps)) << "run " << run;
    EXPECT_EQ(steps, 60u) << "run " << run;
  }
}

}  // namespace
}  // namespace fzm::sim
