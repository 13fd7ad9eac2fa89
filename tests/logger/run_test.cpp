// The logger with real services: a lockstep simulator run (fzm-sim +
// fzm-navigator, started by `fzm run --record`) drawn by `fzm plot`, and the
// same kind of recording replayed into a fresh fzm-navigator, which answers
// every replayed step as it did in the recorded run.
#include <unistd.h>

#include <filesystem>
#include <map>
#include <mutex>
#include <set>

#include <gtest/gtest.h>

#include "../figures/png.hpp"
#include "fzm/dds/participant.hpp"
#include "fzm/dds/topics.hpp"
#include "fzm/logger/decode.hpp"
#include "fzm/logger/plot.hpp"
#include "fzm/logger/store.hpp"
#include "fzm/msg/mobile.h"
#include "fzm/sim/summary.hpp"
#include "fzm/testing/harness.hpp"
#include "record_run.hpp"

namespace {

using namespace std::chrono_literals;
using namespace fzm::logger;
namespace fs = std::filesystem;
namespace msg = fzm::msg;
using fzm::figures::testing::Png;
using fzm::testing::command_for;

const fs::path kScenario = fs::path(FZM_SOURCE_DIR) / "scenarios" / "robuter" / "local_a.yaml";

fs::path scratch(const std::string& name) {
  return fzm::logger::testing::scratch("run", name);
}

// The first sample per step of a recorded topic (robot r1).
template <class T>
std::map<std::uint64_t, T> by_step(const fs::path& db, const std::string& topic) {
  LogFile log(db.string());
  std::map<std::uint64_t, T> out;
  const auto* t = log.find_topic(topic);
  if (t == nullptr) return out;
  log.for_each_sample({t->id}, [&](const StoredSample& s) {
    T v;
    if (decode_generated(s, v) && v.robot_id().to_string() == "r1") out.emplace(v.step(), v);
    return true;
  });
  return out;
}

TEST(LoggerPlot, DrawsARecordedNavigatorRunWhereTheSimulatorSaysTheRobotWent) {
  fzm::testing::DomainLease domain;
  const auto dir = scratch("plot");
  const auto db = dir / "run.db";
  const auto summary = fzm::logger::testing::record_run(domain.id(), kScenario, db, 200);
  ASSERT_EQ(summary.robots.size(), 1U);
  const auto png_file = dir / "run.png";
  {
    fzm::testing::ProcessGroup procs(domain.id());
    auto& plot =
        procs.start("plot", command_for("fzm", {"plot", db.string(), "-o", png_file.string(), "--width",
                                                "800", "--scenario", kScenario.string()}));
    const auto status = plot.wait_for(60s);
    ASSERT_TRUE(status.has_value());
    ASSERT_TRUE(status->success()) << status->describe();
  }
  const Png png(png_file);
  ASSERT_EQ(png.width(), 800);
  ASSERT_EQ(png.height(), 640);

  // Where things land: the same extraction and viewport the command used.
  LogFile log(db.string());
  PlotOptions o;
  o.robot_radius_m["r1"] = 0.35;
  const RecordedRun run = extract(log, o);
  ASSERT_EQ(run.mobile.robots.size(), 1U);
  const auto& path = run.mobile.robots[0].samples;
  ASSERT_GE(path.size(), 200U);
  // The path drawn is the path the simulator drove: it ends at its final
  // pose (the summary prints 9 decimals).
  EXPECT_NEAR(path.back().position.x, summary.robots[0].final_pose.x, 1e-6);
  EXPECT_NEAR(path.back().position.y, summary.robots[0].final_pose.y, 1e-6);
  EXPECT_NEAR(path.front().position.x, 1.5, 1e-9);  // the scenario's start
  fzm::figures::MobileOptions mo;
  mo.width_px = 800;
  mo.height_px = 640;
  const auto view = fzm::figures::viewport(run.mobile, mo);
  std::map<std::string, fzm::figures::Point> centre;
  for (const auto& b : run.mobile.bodies) centre[b.id] = b.shape.centre;
  ASSERT_TRUE(centre.count("wall/south") && centre.count("obstacle/box"));
  const auto wall = view.to_pixel(centre["wall/south"]);
  EXPECT_TRUE(png.at(wall.x, wall.y).grey()) << "south wall at " << wall.x << "," << wall.y;
  const auto box = view.to_pixel(centre["obstacle/box"]);
  EXPECT_TRUE(png.at(box.x, box.y).grey()) << "box at " << box.x << "," << box.y;
  const auto start = view.to_pixel(path.front().position);
  const auto s = png.at(start.x, start.y);
  EXPECT_TRUE(s.g > s.r + 60 && s.g > s.b + 60) << "start marker green: " << s.r << "," << s.g << "," << s.b;
  const auto end = view.to_pixel(path.back().position);
  EXPECT_TRUE(png.at(end.x, end.y).coloured()) << "path end";
  const auto floor = view.to_pixel({3, 8.5});  // far from the path, the box and the walls
  EXPECT_TRUE(png.at(floor.x, floor.y).white());
  fs::remove_all(dir);
}

TEST(LoggerReplay, DrivesAFreshNavigatorThatAnswersEveryReplayedStepAsRecorded) {
  fzm::testing::DomainLease domain;
  const auto dir = scratch("drive");
  const auto db = dir / "run.db";
  // The recording is this test's fixture, made once: `fzm run --record`
  // starts step 0 only when the logger has matched every writer of the run
  // (LoggerRunRecord.* in complete_test.cpp checks that it holds every step).
  fzm::logger::testing::record_run(domain.id(), kScenario, db, 60);
  const auto states = by_step<msg::MobileState>(db, "fzm/mobile/state");
  const auto recorded = by_step<msg::DriveCommand>(db, "fzm/mobile/drive_cmd");
  const auto recorded_status = by_step<msg::NavigationStatus>(db, "fzm/nav/status");
  ASSERT_EQ(states.size(), 61U) << "steps 0..60";
  ASSERT_GE(recorded.size(), 60U) << "a command for each of steps 0..59";

  fzm::dds::Participant participant({.domain_id = domain.id()});
  std::mutex mutex;  // guards the two maps (middleware threads write them)
  std::map<std::uint64_t, msg::DriveCommand> answered;
  std::map<std::uint64_t, std::string> status_robot;
  std::map<std::uint64_t, std::uint32_t> status_goal;
  const fzm::dds::EndpointOptions keep_all{.depth = 0};
  fzm::dds::Reader<msg::DriveCommand> commands(
      participant, fzm::dds::topics::kDriveCommand,
      [&](const msg::DriveCommand& c, const fzm::dds::SampleMeta&) {
        std::lock_guard lock(mutex);
        answered.emplace(c.step(), c);
      },
      keep_all);
  fzm::dds::Reader<msg::NavigationStatus> status(
      participant, fzm::dds::topics::kNavStatus,
      [&](const msg::NavigationStatus& st, const fzm::dds::SampleMeta&) {
        std::lock_guard lock(mutex);
        status_robot.emplace(st.step(), st.robot_id().to_string());
        status_goal.emplace(st.step(), st.goal_id());
      },
      keep_all);

  fzm::testing::ProcessGroup procs(domain.id());
  // The replay is 100 times slower than recorded, so a 5 ms pause of the
  // recorded run (a busy machine) becomes 0.5 s, the navigator's default
  // input deadline; a stop it commanded then would change its answers.
  procs.start("navigator", command_for("fzm-navigator", {"--log-level", "warn", "--input-deadline", "10"}));
  ASSERT_TRUE(commands.wait_for_matched(1, 30s)) << "fzm-navigator's drive command writer";
  // The simulator's topics only: clock, state, scan, local goal; the
  // navigator's own commands stay out. 100 times slower than recorded (a
  // lockstep run is as fast as the navigator answers), after every topic
  // has the navigator as a reader.
  auto& replay = procs.start(
      "replay", command_for("fzm", {"replay", db.string(), "--include", "fzm/sim/clock", "--include",
                                    "fzm/mobile/state", "--include", "fzm/mobile/scan", "--include",
                                    "fzm/nav/local_goal", "--rate", "0.01", "--wait-for-readers", "1",
                                    "--start-delay", "0.5", "--log-level", "warn"}));
  const auto replayed = replay.wait_for(120s);
  ASSERT_TRUE(replayed.has_value());
  ASSERT_TRUE(replayed->success()) << replayed->describe();
  // Every replayed step should be answered. The navigator's command writer
  // keeps a backlog of kWriterBacklog (32) samples (fzm/dds/qos.hpp), so a
  // reader a loaded machine delays has its losses repaired, but no further
  // back: ask for 90 %, and name the steps missing.
  const std::size_t wanted = states.size() * 9 / 10;
  const bool enough = fzm::testing::wait_until(
      [&] {
        std::lock_guard lock(mutex);
        return answered.size() >= states.size() && status_robot.size() >= states.size();
      },
      10s);
  std::lock_guard lock(mutex);
  std::string unanswered;
  for (const auto& [step, st] : states) {
    if (answered.count(step) == 0) unanswered += " " + std::to_string(step);
  }
  EXPECT_TRUE(enough || (answered.size() >= wanted && status_robot.size() >= wanted))
      << answered.size() << " commands and " << status_robot.size() << " statuses for " << states.size()
      << " replayed steps; no command for" << unanswered;
  std::size_t compared = 0;
  for (const auto& [step, c] : answered) {
    EXPECT_TRUE(states.count(step)) << "a command for step " << step << ", which was not replayed";
    EXPECT_EQ(c.robot_id().to_string(), "r1");
    const auto r = recorded.find(step);
    if (r == recorded.end()) continue;  // the recorded run's last step went unanswered when the sim stopped
    // Same inputs, same controller: the same answer as in the recorded run,
    // once both had the same goal (the recorded run can answer its first
    // step before the latched goal reaches it; the replay's order differs).
    const auto rs = recorded_status.find(step);
    const auto ps = status_goal.find(step);
    if (rs == recorded_status.end() || ps == status_goal.end() || rs->second.goal_id() == 0 ||
        rs->second.goal_id() != ps->second)
      continue;
    ++compared;
    EXPECT_DOUBLE_EQ(c.delta_heading_rad(), r->second.delta_heading_rad()) << "step " << step;
    EXPECT_DOUBLE_EQ(c.delta_speed_mps(), r->second.delta_speed_mps()) << "step " << step;
  }
  EXPECT_GE(compared, wanted - 2) << "answers compared with the recorded run";
  for (const auto& [step, robot] : status_robot) EXPECT_EQ(robot, "r1") << "status of step " << step;
  fs::remove_all(dir);
}

}  // namespace
