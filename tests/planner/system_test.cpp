// The chapter's §5.3 experiments end to end: fzm-sim (lockstep) +
// fzm-navigator + fzm-planner as real processes over DDS, the test
// watching the topics. Each run ends by itself (the scenario's goal or its
// step limit); ground truth comes from the simulator's summary (distance to
// the world's place, collisions) and from the states it published.
// FZM_SIM_BIN / FZM_NAVIGATOR_BIN / FZM_PLANNER_BIN swap any component.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <variant>

#include "chapter_plans.hpp"
#include "fzm/dds/participant.hpp"
#include "fzm/planner/map.hpp"
#include "fzm/planner/planner.hpp"
#include "fzm/sim/loader.hpp"
#include "fzm/sim/summary.hpp"
#include "fzm/testing/harness.hpp"

namespace fzm::planner {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using fzm::testing::command_for;

const std::string kOffice = std::string(FZM_SOURCE_DIR) + "/scenarios/office/";

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The plan as published on fzm/mission/plan, read back into the planner's
// steps (the idl's actions are in Action's order) on the shipped map.
const TopologicalMap& office_map() {
  static const TopologicalMap map = load_map(kOffice + "map.yaml");
  return map;
}

std::vector<PlanStep> steps_of(const msg::Plan& p) {
  std::vector<PlanStep> out;
  for (const auto& s : p.steps()) {
    PlanStep step;
    step.action = static_cast<Action>(static_cast<int>(s.action()));
    step.object = s.object_id();
    const auto sector = office_map().find_sector(s.sector());
    EXPECT_TRUE(sector) << s.sector();
    step.sector = sector.value_or(0);
    out.push_back(step);
  }
  return out;
}

// "<verb> <object>" in the chapter's verbs, as `fzm plan` prints them.
std::vector<std::string> names(const msg::Plan& p) {
  const std::vector<PlanStep> steps = steps_of(p);
  const std::vector<Verb> verbs = chapter_verbs(steps);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < steps.size(); ++i)
    out.push_back(std::string(to_string(verbs[i])) + " " + steps[i].object);
  return out;
}

using namespace chapter_text;

// What the test sees on the topics during a run.
struct Watcher {
  explicit Watcher(int domain)
      : participant({.domain_id = domain, .name = "system-test"}),
        plans(participant, dds::topics::kPlan,
              [this](const msg::Plan& p, const dds::SampleMeta&) {
                std::lock_guard lock(mutex);
                plan[p.robot_id().to_string()].push_back(p);
              }),
        statuses(participant, dds::topics::kMissionStatus,
                 [this](const msg::MissionStatus& s, const dds::SampleMeta&) {
                   std::lock_guard lock(mutex);
                   status[s.robot_id().to_string()] = s;
                 }),
        states(participant, dds::topics::kMobileState,
               [this](const msg::MobileState& s, const dds::SampleMeta&) {
                 std::lock_guard lock(mutex);
                 path[s.robot_id().to_string()].push_back({s.pose().x_m(), s.pose().y_m()});
                 at_step[s.robot_id().to_string()][s.step()] = {s.pose().x_m(), s.pose().y_m()};
               }),
        local_goals(participant, dds::topics::kLocalGoal,
                    [this](const msg::LocalGoal& g, const dds::SampleMeta&) {
                      std::lock_guard lock(mutex);
                      auto& v = goals[g.robot_id().to_string()];
                      if (g.active() && (v.empty() || v.back().first != g.goal_id()))
                        v.push_back({g.goal_id(), {g.position().x_m(), g.position().y_m()}});
                    }),
        step_statuses(participant, dds::topics::kStepStatus,
                      [this](const msg::StepStatus& s, const dds::SampleMeta&) {
                        std::lock_guard lock(mutex);
                        steps[s.robot_id().to_string()].push_back(s);
                      }),
        world(participant, dds::topics::kWorld, [this](const msg::WorldObstacles& w, const dds::SampleMeta&) {
          std::lock_guard lock(mutex);
          for (const auto& o : w.obstacles()) obstacles[o.id()] = o;
        }) {}

  dds::Participant participant;
  std::mutex mutex;  // guards the records
  std::map<std::string, std::vector<msg::Plan>> plan;
  std::map<std::string, msg::MissionStatus> status;
  std::map<std::string, std::vector<std::pair<double, double>>> path;
  std::map<std::string, std::map<unsigned long long, std::pair<double, double>>>
      at_step;                                                // sim step -> position
  std::map<std::string, std::vector<msg::StepStatus>> steps;  // the geometric level's reports
  // the local goals sent to the navigator, in order: the geometric level's via points
  std::map<std::string, std::vector<std::pair<std::uint32_t, std::pair<double, double>>>> goals;
  std::map<std::string, msg::Obstacle> obstacles;
  dds::Reader<msg::Plan> plans;
  dds::Reader<msg::MissionStatus> statuses;
  dds::Reader<msg::MobileState> states;
  dds::Reader<msg::LocalGoal> local_goals;
  dds::Reader<msg::StepStatus> step_statuses;
  dds::Reader<msg::WorldObstacles> world;
};

struct RunResult {
  sim::Summary summary;
  int exit_code = -1;
};

class Experiments : public ::testing::Test {
 protected:
  Experiments() : dir_(fs::temp_directory_path() / ("fzm-planner-system-" + domain_.str())) {
    fs::create_directories(dir_);
  }
  ~Experiments() override { fs::remove_all(dir_); }

  // Runs `scenario` to its end; planner arguments beyond --map, and navigator ones, may be added.
  RunResult run(const fs::path& scenario, std::vector<std::string> planner_args = {},
                std::vector<std::string> navigator_args = {}) {
    std::vector<std::string> args{"--map", kOffice + "map.yaml"};
    args.insert(args.end(), planner_args.begin(), planner_args.end());
    procs_.start("planner", command_for("fzm-planner", args));
    // As in the office scenarios: under the planner, stuck is replanned and
    // the navigator's own escape stays off (with it on, experiment 4 failed
    // in 2 of 3 runs: the escape and the replanning fought).
    std::vector<std::string> nav{"--exit-on-clock-end", "--escape", "off"};
    nav.insert(nav.end(), navigator_args.begin(), navigator_args.end());
    procs_.start("navigator", command_for("fzm-navigator", nav));
    const fs::path summary = dir_ / "summary.json";
    // Step 0 waits for the navigator, the planner and this test to read the states.
    auto& sim = procs_.start("sim", command_for("fzm-sim", {"--scenario", scenario.string(), "--summary",
                                                            summary.string(), "--min-subscribers", "3"}));
    RunResult r;
    const auto status = sim.wait_for(240s);
    EXPECT_TRUE(status.has_value()) << "fzm-sim did not end within 240 s";
    if (!status) return r;
    r.exit_code = status->shell_code();
    EXPECT_TRUE(fs::exists(summary)) << "no summary from fzm-sim (exit " << r.exit_code << ")";
    if (fs::exists(summary)) r.summary = sim::summary_from_json(read_text(summary));
    return r;
  }

  // Every robot's mission met, at the world's place, without a collision.
  void expect_arrived(const RunResult& r) {
    EXPECT_EQ(r.exit_code, 0) << sim::to_text(r.summary);
    EXPECT_TRUE(r.summary.goals_met);
    EXPECT_EQ(r.summary.collisions, 0u);
    for (const auto& g : r.summary.goals) {
      EXPECT_TRUE(g.met) << g.subject;
      EXPECT_GE(g.distance, 0.0) << g.subject;
      EXPECT_LE(g.distance, 0.5) << g.subject << ": the planner said arrived, the world disagrees";
    }
    std::lock_guard lock(watch_.mutex);
    for (const auto& [robot, s] : watch_.status)
      EXPECT_EQ(s.state(), msg::MISSION_ARRIVED) << robot << ": " << s.reason();
  }

  std::vector<std::string> first_plan(const std::string& robot) {
    std::lock_guard lock(watch_.mutex);
    const auto& v = watch_.plan[robot];
    return v.empty() ? std::vector<std::string>{} : names(v.front());
  }

  // The first plan published for the robot, in the chapter's words.
  std::string first_plan_prose(const std::string& robot) {
    std::lock_guard lock(watch_.mutex);
    const auto& v = watch_.plan[robot];
    return v.empty() ? std::string{} : plan_prose(steps_of(v.front()), office_map());
  }

  fzm::testing::DomainLease domain_;
  fzm::testing::ProcessGroup procs_{domain_.id()};
  Watcher watch_{domain_.id()};
  fs::path dir_;
};

TEST_F(Experiments, Experiment1CorridorToDesk) {
  const RunResult r = run(kOffice + "exp1.yaml");
  expect_arrived(r);
  EXPECT_EQ(first_plan("r1"), (std::vector<std::string>{"follow-corridor C1", "traverse-junction J1",
                                                        "follow-corridor C2", "get-close-to D4", "cross D4",
                                                        "traverse-room R2", "get-close-to desk"}));
  EXPECT_EQ(first_plan_prose("r1"), kChapterExperiment1);
}

TEST_F(Experiments, Experiment2RoomToCorridor) {
  const RunResult r = run(kOffice + "exp2.yaml");
  expect_arrived(r);
  EXPECT_EQ(first_plan("r1"),
            (std::vector<std::string>{"traverse-room R1", "get-close-to D1", "cross D1",
                                      "reverse-junction J1", "follow-corridor C1", "get-close-to c1_goal"}));
  EXPECT_EQ(words(first_plan_prose("r1")), words(kChapterExperiment2)) << first_plan_prose("r1");
}

const std::vector<std::string> kExp3 = {"traverse-room R1",     "get-close-to D1",      "cross D1",
                                        "traverse-corridor C2", "get-close-to D7",      "cross D7",
                                        "traverse-room R4",     "get-close-to bookcase"};

TEST_F(Experiments, Experiment3RoomToBookcase) {
  const RunResult r = run(kOffice + "exp3.yaml");
  expect_arrived(r);
  EXPECT_EQ(first_plan("r1"), kExp3);
  EXPECT_EQ(first_plan_prose("r1"), kChapterExperiments3And4);
  std::cout << "experiment 3: " << r.summary.steps << " steps, " << r.summary.sim_time_s << " s simulated, "
            << r.summary.wall_time_s << " s wall\n";
}

// The unexpected box in R4 (not in the topological map) is avoided.
TEST_F(Experiments, Experiment4UnexpectedObstacleAvoided) {
  const RunResult r = run(kOffice + "exp4.yaml");
  expect_arrived(r);
  EXPECT_EQ(first_plan("r1"), kExp3);
  EXPECT_EQ(first_plan_prose("r1"), kChapterExperiments3And4);
  std::lock_guard lock(watch_.mutex);
  ASSERT_EQ(watch_.obstacles.count("obstacle/unexpected_box"), 1u)
      << "the scenario's box is not in the world";
  const auto& box = watch_.obstacles.at("obstacle/unexpected_box");
  const double bx = box.pose().x_m(), by = box.pose().y_m();
  const double hx = box.size_x_m() / 2, hy = box.size_y_m() / 2;
  double nearest = INFINITY;
  for (const auto& [x, y] : watch_.path["r1"]) {
    const double dx = std::max(std::abs(x - bx) - hx, 0.0);
    const double dy = std::max(std::abs(y - by) - hy, 0.0);
    nearest = std::min(nearest, std::hypot(dx, dy));
  }
  // It was on the way (the robot came near it) and never touched (robot radius 0.35 m).
  EXPECT_LT(nearest, 1.5);
  EXPECT_GT(nearest, 0.35);
}

// Experiment 4 as the chapter writes it (issue 18, item 2): what the hierarchy did about a box.
struct Reaction {
  std::size_t revisions = 0;         // distinct plan revisions published (1 = never replanned)
  unsigned replans = 0;              // the mission status's count
  std::vector<std::string> stuck;    // the geometric level's step statuses that name a stuck navigator
  std::vector<std::string> blocked;  // gateways reported blocked
};

// The scenario's one timed add_obstacle: its step and the box.
std::pair<std::uint64_t, sim::Obstacle> appearing_box(const sim::Scenario& sc) {
  for (const auto& e : sc.events)
    if (const auto* a = std::get_if<sim::AddObstacle>(&e.change)) return {e.at_step, a->obstacle};
  ADD_FAILURE() << sc.source << ": no add_obstacle event";
  return {};
}

// Distance from (x, y) to an axis-aligned box of half sizes hx, hy at (bx, by).
double to_box(double x, double y, double bx, double by, double hx, double hy) {
  return std::hypot(std::max(std::abs(x - bx) - hx, 0.0), std::max(std::abs(y - by) - hy, 0.0));
}

class Experiment4 : public Experiments {
 protected:
  // Runs the scenario and checks the box appeared with the robot in C2, out of its sensors' range.
  RunResult run_appearing(const std::string& file) {
    const sim::Scenario sc = sim::load_scenario_file(kOffice + file);
    std::tie(appears_at_, box_) = appearing_box(sc);
    EXPECT_EQ(box_.shape.kind, sim::ShapeKind::kBox);
    half_ = {box_.shape.size_x_m / 2, box_.shape.size_y_m / 2};
    EXPECT_GT(appears_at_, 0u) << "the box must appear on the way, not at step 0";
    const RunResult r = run(kOffice + file);
    std::lock_guard lock(watch_.mutex);
    const auto& at = watch_.at_step["r1"];
    const auto it = at.find(appears_at_);
    EXPECT_NE(it, at.end()) << "no robot state at step " << appears_at_;
    if (it != at.end()) {
      const auto [x, y] = it->second;
      EXPECT_TRUE(x > 8.0 && x < 20.0 && y > 7.0 && y < 9.0)
          << "the robot is not in C2 when the box appears: (" << x << ", " << y << ")";
      const double d = to_box(x, y, box_.pose.x, box_.pose.y, half_.first, half_.second);
      EXPECT_GT(d, sc.world.robots.at(0).sensors.max_range_m) << "the box appeared within sensor range";
      std::cout << file << ": box appears at step " << appears_at_ << ", robot at (" << x << ", " << y
                << "), " << d << " m from it\n";
    }
    return r;
  }

  Reaction reaction() {
    std::lock_guard lock(watch_.mutex);
    Reaction out;
    std::set<std::pair<unsigned long long, unsigned long>> revs;
    for (const auto& p : watch_.plan["r1"]) revs.insert({p.epoch(), p.revision()});
    out.revisions = revs.size();
    out.replans = watch_.status["r1"].replans();
    for (const auto& s : watch_.steps["r1"]) {
      if (s.reason().find("stuck") != std::string::npos) out.stuck.push_back(s.reason());
      if (s.state() == msg::STEP_BLOCKED && !s.blocked_gateway().empty())
        out.blocked.push_back(s.blocked_gateway());
    }
    return out;
  }

  // Whether the geometric level's local path (its consecutive via points) runs through the box:
  // the robot had to leave it to go round.
  bool path_crosses_box() {
    std::lock_guard lock(watch_.mutex);
    const auto& g = watch_.goals["r1"];
    for (std::size_t i = 1; i < g.size(); ++i) {
      const auto [ax, ay] = g[i - 1].second;
      const auto [bx, by] = g[i].second;
      for (int k = 0; k <= 100; ++k) {
        const double t = k / 100.0;
        if (to_box(ax + t * (bx - ax), ay + t * (by - ay), box_.pose.x, box_.pose.y, half_.first,
                   half_.second) == 0.0)
          return true;
      }
    }
    return false;
  }

  // Whether a via point lies inside the box.
  bool via_point_in_box() {
    std::lock_guard lock(watch_.mutex);
    for (const auto& [id, p] : watch_.goals["r1"])
      if (to_box(p.first, p.second, box_.pose.x, box_.pose.y, half_.first, half_.second) == 0.0) return true;
    return false;
  }

  // The nearest the robot came to the box, after it appeared.
  double clearance() {
    std::lock_guard lock(watch_.mutex);
    double nearest = INFINITY;
    for (const auto& [step, xy] : watch_.at_step["r1"])
      if (step >= appears_at_)
        nearest = std::min(nearest,
                           to_box(xy.first, xy.second, box_.pose.x, box_.pose.y, half_.first, half_.second));
    return nearest;
  }

  std::uint64_t appears_at_ = 0;
  sim::Obstacle box_;
  std::pair<double, double> half_{0.0, 0.0};
};

// Experiment 4 as the chapter writes it: the box appears in R4 on the geometric level's local path while the
// robot is in C2 and cannot see it. The hierarchy keeps its one plan (0 replans, one revision), the robot
// arrives without touching the box, and the reactive level goes round it alone: 0 via points skipped. Two
// via points lie 0.18 and 0.03 m from the box, nearer than the navigator goes; they count as passed when the
// robot has gone by them (the geometric level's passing rule, docs/planner.md, "Experiment 4 as written").
TEST_F(Experiment4, AsWrittenGoneRoundWithoutReplan) {
  const RunResult r = run_appearing("exp4_as_written.yaml");
  expect_arrived(r);
  EXPECT_EQ(first_plan("r1"), kExp3);
  const Reaction h = reaction();
  EXPECT_EQ(h.replans, 0u);
  EXPECT_EQ(h.revisions, 1u) << "the plan was revised";
  EXPECT_THAT(h.blocked, ::testing::IsEmpty());
  EXPECT_TRUE(path_crosses_box()) << "the box is not on the geometric level's path: nothing to go round";
  EXPECT_FALSE(via_point_in_box());
  // The reactive level alone went round it: the navigator never stuck, so no via point skipped, no sub-goals
  // planned again, no door approached again (issue 18, item 2).
  EXPECT_THAT(h.stuck, ::testing::IsEmpty());
  const double c = clearance();
  // On the way (came within 1.0 m of the box, robot centre to its surface) and never touched it (robot
  // radius 0.35 m plus 0.1 m).
  EXPECT_LT(c, 1.0);
  EXPECT_GT(c, 0.45);
  std::cout << "experiment 4 as written: " << r.summary.steps << " steps, clearance to the box " << c
            << " m (robot centre), " << h.replans << " replans, " << h.revisions << " plan revision(s), "
            << h.stuck.size() << " via points skipped\n";
}

// A box across C2 between D5 and D7 (0.02 m to each wall): the reactive level cannot pass, the geometric
// level reports D7 blocked and the topological level replans through D5, R3 and D6, and the robot arrives.
TEST_F(Experiment4, CorridorBlockedIsReplannedAround) {
  const RunResult r = run_appearing("exp4_corridor_blocked.yaml");
  expect_arrived(r);
  EXPECT_EQ(first_plan("r1"), kExp3);
  const Reaction h = reaction();
  EXPECT_GE(h.replans, 1u);
  EXPECT_GE(h.revisions, 2u);
  EXPECT_THAT(h.blocked, ::testing::Contains("D7"));
  std::vector<std::string> last;
  {
    std::lock_guard lock(watch_.mutex);
    ASSERT_FALSE(watch_.plan["r1"].empty());
    last = names(watch_.plan["r1"].back());
  }
  EXPECT_THAT(last, ::testing::IsSupersetOf({"cross D5", "cross D6", "get-close-to bookcase"}));
  EXPECT_THAT(last, ::testing::Not(::testing::Contains("cross D7")));
  const double c = clearance();
  EXPECT_GT(c, 0.35) << "touched the box";
  std::cout << "experiment 4, corridor blocked: " << r.summary.steps << " steps, clearance to the box " << c
            << " m (robot centre), " << h.replans << " replans, " << h.stuck.size()
            << " stuck reports, blocked:";
  for (const auto& g : h.blocked) std::cout << " " << g;
  std::cout << "\n";
}

// D7 closes while the robot is on its way: blocked, replanned, arrived through D5, R3 and D6.
TEST_F(Experiments, ClosedDoorOnTheWayIsReplannedAround) {
  const RunResult r = run(kOffice + "d7_closed.yaml");
  expect_arrived(r);
  EXPECT_EQ(first_plan("r1"), kExp3);
  std::lock_guard lock(watch_.mutex);
  EXPECT_GE(watch_.status["r1"].replans(), 1u);
  ASSERT_GE(watch_.plan["r1"].size(), 2u);
  const auto last = names(watch_.plan["r1"].back());
  EXPECT_THAT(last, ::testing::IsSupersetOf({"cross D5", "cross D6", "get-close-to bookcase"}));
  EXPECT_THAT(last, ::testing::Not(::testing::Contains("cross D7")));
  for (const auto& [x, y] : watch_.path["r1"])
    EXPECT_FALSE(std::abs(x - 20.0) < 0.3 && std::abs(y - 8.0) < 0.7);
}

// Issue 19 item 3: a walker stands in D7 all along. The navigator (tracking
// on) tracks it; standing in the next door for 3 s it blocks D7 by an
// obstacle, and the robot is routed round through D5, R3 and D6.
TEST_F(Experiments, WalkerStandingInADoorIsRoutedAround) {
  const RunResult r = run(kOffice + "d7_walker.yaml", {},
                          {"--params", std::string(FZM_SOURCE_DIR) + "/config/navigator_tracking.yaml"});
  expect_arrived(r);
  EXPECT_EQ(first_plan("r1"), kExp3);
  std::lock_guard lock(watch_.mutex);
  const auto& reports = watch_.steps["r1"];
  const auto blocked = std::find_if(reports.begin(), reports.end(), [](const msg::StepStatus& s) {
    return s.state() == msg::STEP_BLOCKED && s.blocked_gateway() == "D7";
  });
  ASSERT_NE(blocked, reports.end()) << "D7 was never reported blocked";
  EXPECT_EQ(blocked->reason().rfind("obstacle in D7", 0), 0u) << blocked->reason();
  std::cout << "walker in D7: " << blocked->reason() << "; " << r.summary.steps << " steps, "
            << r.summary.sim_time_s << " s simulated, " << watch_.status["r1"].replans() << " replan(s)\n";
  ASSERT_GE(watch_.plan["r1"].size(), 2u);
  const auto last = names(watch_.plan["r1"].back());
  EXPECT_THAT(last, ::testing::IsSupersetOf({"cross D5", "cross D6", "get-close-to bookcase"}));
  EXPECT_THAT(last, ::testing::Not(::testing::Contains("cross D7")));
  for (const auto& [x, y] : watch_.path["r1"])
    EXPECT_FALSE(std::abs(x - 20.0) < 0.3 && std::abs(y - 8.0) < 0.7) << x << ", " << y;
}

// Issue 19 item 3: a walker stands 25 s in D1, R1's only door (from 1.6 s
// to 26.6 s simulated). D1 is blocked by an obstacle, no route avoids it,
// the same route comes back and the robot waits before D1 until the walker
// has gone; the mission never fails and arrives.
TEST_F(Experiments, WalkerStandingInTheOnlyDoorIsWaitedFor) {
  const RunResult r = run(kOffice + "d1_walker.yaml", {},
                          {"--params", std::string(FZM_SOURCE_DIR) + "/config/navigator_tracking.yaml"});
  expect_arrived(r);
  std::lock_guard lock(watch_.mutex);
  const auto& reports = watch_.steps["r1"];
  const auto has = [&](const std::string& text) {
    return std::find_if(reports.begin(), reports.end(),
                        [&](const msg::StepStatus& s) { return s.reason().find(text) != std::string::npos; });
  };
  const auto blocked = has("obstacle in D1");
  ASSERT_NE(blocked, reports.end()) << "D1 was never reported blocked by an obstacle";
  EXPECT_EQ(blocked->state(), msg::STEP_BLOCKED);
  const auto waiting = has("waiting before D1");
  const auto clear = has("D1 is clear: going on");
  ASSERT_NE(waiting, reports.end());
  ASSERT_NE(clear, reports.end());
  // It went on only after the walker had left (26.6 s = step 532), and held still till then.
  const double dt = 0.05;
  EXPECT_GE(static_cast<double>(clear->origin().step()) * dt, 26.6) << clear->origin().step();
  const auto& at = watch_.at_step["r1"];
  const auto from = at.lower_bound(waiting->origin().step() + 20);  // stopping from door speed takes < 1 s
  const auto to = at.lower_bound(clear->origin().step());
  ASSERT_NE(from, at.end());
  for (auto it = from; it != to; ++it) {
    EXPECT_NEAR(it->second.first, from->second.first, 0.05) << it->first;
    EXPECT_NEAR(it->second.second, from->second.second, 0.05) << it->first;
  }
  EXPECT_GT(from->second.second, 10.3) << "held on R1's side, in front of D1";
  std::cout << "walker in D1: blocked at step " << blocked->origin().step() << ", waited at ("
            << from->second.first << ", " << from->second.second << ") from step " << waiting->origin().step()
            << " to " << clear->origin().step() << "; " << r.summary.steps << " steps, "
            << watch_.status["r1"].replans() << " replan(s)\n";
  // The replan took D1 again.
  ASSERT_GE(watch_.plan["r1"].size(), 2u);
  EXPECT_THAT(names(watch_.plan["r1"].back()), ::testing::Contains("cross D1"));
  EXPECT_EQ(watch_.status["r1"].replans(), 1u);
}

// Two robots sent to different goals at once, on routes that share J1 and C2.
TEST_F(Experiments, TwoRobotsToDifferentGoals) {
  // The office world with a second robot, and a scenario for both.
  std::string world = read_text(kOffice + "world.yaml");
  const auto robots = world.rfind("\nrobots:");
  ASSERT_NE(robots, std::string::npos);
  ASSERT_EQ(world.find("\n", robots + 1) != std::string::npos, true);
  const auto r1 = world.find("  - id: r1", robots);
  ASSERT_NE(r1, std::string::npos);
  std::string r2 = world.substr(r1);
  r2.replace(r2.find("id: r1"), 6, "id: r2");
  world += (world.back() == '\n' ? "" : "\n") + r2;
  std::ofstream(dir_ / "world.yaml") << world;
  std::ofstream(dir_ / "two.yaml") << "name: office_two_robots\n"
                                      "world: world.yaml\n"
                                      "clock: {dt_s: 0.05, mode: lockstep}\n"
                                      "end: {step_limit: 16000}\n"
                                      "lockstep: {robots: [r1, r2]}\n"
                                      "starts:\n"
                                      "  - {robot: r1, pose: {x: 2.5, y: 13, theta_deg: 0}}\n"
                                      "  - {robot: r2, pose: {x: 7, y: 1.0, theta_deg: 90}}\n"
                                      "goals:\n"
                                      "  - {robot: r1, place: R4/bookcase, tolerance_m: 0.5}\n"
                                      "  - {robot: r2, place: R2/desk, tolerance_m: 0.5}\n";
  const RunResult r = run(dir_ / "two.yaml");
  expect_arrived(r);
  EXPECT_EQ(r.summary.goals.size(), 2u);
  EXPECT_EQ(first_plan("r1"), kExp3);
  EXPECT_EQ(first_plan("r2"), (std::vector<std::string>{"follow-corridor C1", "traverse-junction J1",
                                                        "follow-corridor C2", "get-close-to D4", "cross D4",
                                                        "traverse-room R2", "get-close-to desk"}));
}

}  // namespace
}  // namespace fzm::planner
