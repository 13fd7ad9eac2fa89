// Moving obstacles over DDS in lockstep (issue 19, item 4): fzm-sim runs a
// scenario of scenarios/movers/, fzm-navigator drives with tracking and the
// guard (config/navigator_tracking.yaml), and this test watches
// fzm/mobile/state and fzm/sim/world. Each case asserts arrival with no
// collision (fzm-sim's ground truth, every step), that the mover and the
// robot really met (so the case can fail), and what the case is about:
//   - a pedestrian head-on along the robot's route: they pass each other;
//   - a cart crossing the route, ignoring the robot: the surface clearance
//     to it (scripted, so known at every step) stays positive;
//   - a walker standing 8 s in the only door: the robot goes through the door
//     only after the walker has left it (it waited, it did not push through).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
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

struct Point {
  double x, y;
};

// A track of fzm/nav/tracks as the test keeps it.
struct SeenTrack {
  std::uint32_t id;
  Point position;
  double vx, vy;
  bool moving;
  double var_x;  // covariance (0, 0)
};

struct MoverRun {
  sim::Summary summary;
  int sim_exit = -1;
  std::map<std::uint64_t, Point> robot;  // by step
  std::map<std::uint64_t, std::map<std::string, Point>>
      movers;  // by step and id ("obstacle/<id>"), from fzm/sim/world
  double min_clearance = std::numeric_limits<double>::infinity();  // oracle: statics and scripted movers
  double min_static_clearance = std::numeric_limits<double>::infinity();  // oracle: statics only
  std::map<std::uint64_t, std::vector<SeenTrack>> tracks;                 // by step, fzm/nav/tracks
  std::size_t track_writers = 0;                                          // most matched at once
  double dt_s = 0.05;

  // The smallest centre distance between the robot and `mover` over the
  // steps fzm/sim/world reported it (every 10 steps while obstacles move).
  double min_distance_to(const std::string& mover) const {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [step, bodies] : movers) {
      const auto r = robot.find(step);
      const auto m = bodies.find("obstacle/" + mover);
      if (r == robot.end() || m == bodies.end()) continue;
      best = std::min(best, std::hypot(r->second.x - m->second.x, r->second.y - m->second.y));
    }
    return best;
  }
  // The first step at which the robot's centre is east of x, or 0.
  std::uint64_t first_step_east_of(double x) const {
    for (const auto& [step, p] : robot)
      if (p.x > x) return step;
    return 0;
  }
};

std::string scenario_path(const std::string& name) {
  return std::string(FZM_SOURCE_DIR) + "/scenarios/movers/" + name + ".yaml";
}

// `params`: fzm-navigator's parameter file (empty: its default, the shipped
// one, which does not track).
MoverRun run_scenario(const std::string& name,
                      const std::string& params = std::string(FZM_SOURCE_DIR) +
                                                  "/config/navigator_tracking.yaml") {
  const std::string path = scenario_path(name);
  const sim::Scenario scenario = sim::load_scenario_file(path);
  const simloop::ClearanceOracle oracle(scenario);
  // A walker's true path is the simulation's (social force), not its script:
  // the walls and boxes alone for the pedestrian's case.
  sim::Scenario statics = scenario;
  statics.world.moving_obstacles.clear();
  const simloop::ClearanceOracle static_oracle(statics);
  fzm::testing::DomainLease domain;
  const std::string summary_file =
      (std::filesystem::temp_directory_path() / ("fzm-movers-" + name + "-" + domain.str() + ".json"))
          .string();
  std::filesystem::remove(summary_file);
  MoverRun run;
  run.dt_s = scenario.clock.dt_s;
  std::mutex m;
  dds::Participant participant({.domain_id = domain.id(), .name = "movers-dds-test"});
  dds::Reader<msg::MobileState> states(
      participant, topics::kMobileState,
      [&](const msg::MobileState& s, const dds::SampleMeta&) {
        const Point p{s.pose().x_m(), s.pose().y_m()};
        const double t = static_cast<double>(s.stamp_ns()) * 1e-9;
        const double cl = oracle(s.robot_id().to_string(), {p.x, p.y}, t);
        const double st = static_oracle(s.robot_id().to_string(), {p.x, p.y}, t);
        std::lock_guard lock(m);
        run.min_static_clearance = std::min(run.min_static_clearance, st);
        run.robot[s.step()] = p;
        run.min_clearance = std::min(run.min_clearance, cl);
      },
      {.depth = 1000});
  dds::Reader<msg::WorldObstacles> world(participant, topics::kWorld,
                                         [&](const msg::WorldObstacles& w, const dds::SampleMeta&) {
                                           std::lock_guard lock(m);
                                           auto& at = run.movers[w.step()];
                                           for (const auto& o : w.obstacles())
                                             if (o.moving()) at[o.id()] = {o.pose().x_m(), o.pose().y_m()};
                                         },
                                         {.depth = 100});
  dds::Reader<msg::TrackedObstacles> tracks(
      participant, topics::kTracks,
      [&](const msg::TrackedObstacles& t, const dds::SampleMeta&) {
        std::vector<SeenTrack> seen;
        for (const auto& o : t.tracks())
          seen.push_back({o.id(),
                          {o.position().x_m(), o.position().y_m()},
                          o.vx_mps(),
                          o.vy_mps(),
                          o.moving(),
                          o.covariance().empty() ? 0.0 : o.covariance()[0]});
        std::lock_guard lock(m);
        run.tracks[t.step()] = std::move(seen);
      },
      {.depth = 1000});
  fzm::testing::ProcessGroup procs(domain.id());
  std::vector<std::string> nav_args{"--exit-on-clock-end", "--log-level", "warn"};
  if (!params.empty()) {
    nav_args.push_back("--params");
    nav_args.push_back(params);
  }
  procs.start("navigator", command_for("fzm-navigator", nav_args));
  const auto started = std::chrono::steady_clock::now();
  auto& simulator =
      procs.start("sim", command_for("fzm-sim", {"--scenario", path, "--summary", summary_file,
                                                 "--min-subscribers", "2", "--log-level", "warn"}));
  std::optional<process::ExitStatus> ended;
  while (!(ended = simulator.wait_for(100ms))) {
    run.track_writers = std::max(run.track_writers, tracks.matched());
    if (std::chrono::steady_clock::now() - started > 300s) break;
  }
  run.sim_exit = ended ? ended->shell_code() : -1;
  std::ifstream in(summary_file);
  std::stringstream text;
  text << in.rdbuf();
  if (!text.str().empty()) run.summary = sim::summary_from_json(text.str());
  std::filesystem::remove(summary_file);
  std::lock_guard lock(m);
  return run;
}

void expect_clean_arrival(const MoverRun& r) {
  ASSERT_FALSE(r.summary.scenario.empty()) << "no summary from fzm-sim (exit " << r.sim_exit << ")";
  EXPECT_TRUE(r.summary.goals_met);
  EXPECT_EQ(r.summary.end, sim::EndReason::kGoalsMet) << sim::to_string(r.summary.end);
  EXPECT_EQ(r.summary.collisions, 0u);
  EXPECT_EQ(r.summary.lockstep_timeouts, 0u);
  EXPECT_EQ(r.summary.refused_commands, 0u);
  EXPECT_FALSE(r.robot.empty());
  EXPECT_FALSE(r.movers.empty()) << "fzm/sim/world never reported the mover";
}

TEST(MoversOverDds, AHeadOnPedestrianAndTheRobotPassEachOther) {
  const MoverRun r = run_scenario("head_on_pedestrian");
  expect_clean_arrival(r);
  // They met: within 1.5 m of each other (centres) at a reported step; the
  // robot's and the walker's radii are 0.35 and 0.25 m.
  const double closest = r.min_distance_to("walker");
  EXPECT_LT(closest, 1.5);
  EXPECT_GT(closest, 0.6);
  EXPECT_GE(r.min_static_clearance, 0.1);  // the walls
  std::printf("[ movers ] head-on pedestrian: %llu steps, closest reported centre distance %.2f m\n",
              static_cast<unsigned long long>(r.summary.steps), closest);
}

// The same run on the wire (item 3): fzm/nav/tracks carries, at the steps
// where fzm/sim/world reported the walker, a moving track within 0.4 m of
// it, coming at the robot (its velocity points west, the walker's way) with
// a finite covariance.
TEST(MoversOverDds, TheNavigatorPublishesItsTrackOfThePedestrian) {
  const MoverRun r = run_scenario("head_on_pedestrian");
  expect_clean_arrival(r);
  ASSERT_FALSE(r.tracks.empty()) << "no fzm/nav/tracks sample";
  EXPECT_GT(r.tracks.size(), r.summary.steps / 2);
  std::size_t compared = 0, matched = 0, westward = 0;
  for (const auto& [step, bodies] : r.movers) {
    const auto w = bodies.find("obstacle/walker");
    const auto t = r.tracks.find(step);
    const auto robot = r.robot.find(step);
    if (w == bodies.end() || t == r.tracks.end() || robot == r.robot.end()) continue;
    if (w->second.x < robot->second.x) continue;  // passed: behind the robot
    if (std::hypot(w->second.x - robot->second.x, w->second.y - robot->second.y) > 4.0) continue;  // in range
    ++compared;
    for (const SeenTrack& k : t->second) {
      if (!k.moving || std::hypot(k.position.x - w->second.x, k.position.y - w->second.y) > 0.4) continue;
      ++matched;
      if (k.vx < -0.3) ++westward;
      EXPECT_TRUE(std::isfinite(k.var_x) && k.var_x > 0.0) << k.var_x;
      break;
    }
  }
  ASSERT_GT(compared, 3u);
  // The tracker confirms a mover after a few scans and calls it moving
  // once it has moved enough (docs/navigator.md): most, not all, of the
  // compared steps.
  EXPECT_GE(matched * 2, compared) << matched << " of " << compared;
  EXPECT_GE(westward * 10, matched * 8) << westward << " of " << matched;
  std::printf("[ movers ] tracks: %zu samples, the walker tracked as moving at %zu of %zu compared steps\n",
              r.tracks.size(), matched, compared);
}

// A navigator that does not track (the shipped file) has the writer of
// fzm/nav/tracks (a recording logger awaits it) but writes nothing on it.
TEST(MoversOverDds, TheShippedNavigatorPublishesNoTracks) {
  const MoverRun r = run_scenario("crossing_cart", "");
  ASSERT_FALSE(r.summary.scenario.empty()) << "no summary from fzm-sim (exit " << r.sim_exit << ")";
  EXPECT_GT(r.summary.steps, 0u);
  EXPECT_TRUE(r.tracks.empty());
  EXPECT_EQ(r.track_writers, 1u);
}

TEST(MoversOverDds, ACrossingCartIsLetPassWithClearance) {
  const MoverRun r = run_scenario("crossing_cart");
  expect_clean_arrival(r);
  const double closest = r.min_distance_to("cart");
  EXPECT_LT(closest, 1.5);
  // Surface clearance to everything, the cart included (its position is a
  // function of time), at every step: no contact, ever.
  EXPECT_GT(r.min_clearance, 0.0);
  std::printf("[ movers ] crossing cart: %llu steps, min clearance %.3f m, closest centre distance %.2f m\n",
              static_cast<unsigned long long>(r.summary.steps), r.min_clearance, closest);
}

TEST(MoversOverDds, TheRobotWaitsForAWalkerStandingInTheDoor) {
  const MoverRun r = run_scenario("door_stopper");
  expect_clean_arrival(r);
  EXPECT_GT(r.min_clearance, 0.0);
  // The walker is in the door (x = 6) from 1.7 s to 9.7 s (its script:
  // 0.82 m at 0.5 m/s, then 8 s standing); the robot's centre crosses the
  // door's line only after that.
  const std::uint64_t crossed = r.first_step_east_of(6.0);
  ASSERT_GT(crossed, 0u) << "the robot never went through the door";
  EXPECT_GT(static_cast<double>(crossed) * r.dt_s, 9.7);
  std::printf("[ movers ] door stopper: %llu steps, through the door at %.2f s, min clearance %.3f m\n",
              static_cast<unsigned long long>(r.summary.steps), static_cast<double>(crossed) * r.dt_s,
              r.min_clearance);
}

}  // namespace
}  // namespace fzm::navigator
