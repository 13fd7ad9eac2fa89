// The planner's contract (docs/planner.md, "fzm-planner: topics (the
// contract)"), clause by clause, for each of its three roles: the whole
// planner (both levels in one program), the topological level alone and the
// geometric level alone. The kit plays the rest of the system with
// FakeRobots (fake_robots.hpp) on a small map of its own, written to a
// temporary directory and given to the target as `--map FILE`: rooms R1 and
// R2 side by side joined by door D3, and a corridor C1 below them joined to
// R1 by D1 and to R2 by D2, every sector frame the odometry frame. Checks
// are on the protocol, the states and the map's route, never on one
// implementation's numbers.
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <optional>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include <spdlog/fmt/fmt.h>

#include "fzm/conform/fake_robots.hpp"
#include "fzm/conform/roles.hpp"

namespace fzm::conform {
namespace {

using namespace std::chrono_literals;
using Level = FakeRobots::Target;

constexpr auto kMatchTimeout = 30s;
constexpr auto kMission = 30s;    // for a mission of a few metres to end
constexpr double kArrival = 0.5;  // m: the contract's arrival check (arrival_tolerance_m)

// The kit's map (docs/planner.md, "Map file"). Every frame is the odometry
// frame, so a step's target is where the fake robot is put or sent.
constexpr const char* kMapYaml = R"(# The conformance kit's map (fzm conform planner, docs/conformance.md).
#   R1 (x 0..5, y 2..6) | D3 at (5, 4) | R2 (x 5..10, y 2..6)
#   D1 at (2, 2)                          D2 at (8, 2)
#   C1 (x 0..10, y 0..2), below both rooms
name: conform
sectors:
  - {id: R1, kind: room, outline: [[0, 2], [5, 2], [5, 6], [0, 6]]}
  - {id: R2, kind: room, outline: [[5, 2], [10, 2], [10, 6], [5, 6]]}
  - {id: C1, kind: corridor, outline: [[0, 0], [10, 0], [10, 2], [0, 2]]}
gateways:
  - id: D1
    kind: door
    width: 1.0
    sides: [{sector: R1, x: 2, y: 2, theta_deg: 90}, {sector: C1, x: 2, y: 2, theta_deg: -90}]
  - id: D2
    kind: door
    width: 1.0
    sides: [{sector: R2, x: 8, y: 2, theta_deg: 90}, {sector: C1, x: 8, y: 2, theta_deg: -90}]
  - id: D3
    kind: door
    width: 1.0
    sides: [{sector: R1, x: 5, y: 4, theta_deg: 180}, {sector: R2, x: 5, y: 4, theta_deg: 0}]
places:
  - {id: desk, sector: R2, x: 8.5, y: 4.5, theta_deg: 0}
  - {id: shelf, sector: R1, x: 1, y: 5, theta_deg: 180}
)";

struct Place {
  double x, y;
};
constexpr Place kDesk{8.5, 4.5};
constexpr Place kShelf{1.0, 5.0};
constexpr Place kStartR1{1.5, 4.0};  // r1 starts here, facing +x
constexpr Place kStartR2{9.0, 3.0};  // r2 (two robots) starts here, facing -x

// The plan the map's route gives from R1 to R2/desk (docs/planner.md, "Plan
// vocabulary"): the direct way through D3 (about 7 m) beats D1, C1, D2 (11 m).
const std::vector<std::string> kRouteToDesk{"traverse-room R1", "get-close-to D3", "cross D3",
                                            "traverse-room R2", "get-close-to desk"};
const std::vector<std::string> kRouteToShelf{"traverse-room R2", "get-close-to D3", "cross D3",
                                             "traverse-room R1", "get-close-to shelf"};

// Polls `condition` every 10 ms for up to `timeout`; true once it holds.
bool fzm_wait(const std::function<bool()>& condition, std::chrono::milliseconds timeout = 10s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

// The map file, in a directory of its own removed with it.
class MapFile {
 public:
  MapFile() {
    std::string dir = (std::filesystem::temp_directory_path() / "fzm-conform-planner-XXXXXX").string();
    if (::mkdtemp(dir.data()) == nullptr)
      throw std::system_error(errno, std::generic_category(), "mkdtemp " + dir);
    dir_ = dir;
    std::ofstream out(path());
    out << kMapYaml;
    if (!out.flush()) throw std::runtime_error("cannot write " + path());
  }
  ~MapFile() {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  MapFile(const MapFile&) = delete;
  MapFile& operator=(const MapFile&) = delete;
  std::string path() const { return (dir_ / "map.yaml").string(); }

 private:
  std::filesystem::path dir_;
};

std::string step_name(const msg::PlanStep& s) {
  static const char* const kVerb[] = {"follow-corridor", "traverse-junction", "traverse-room", "get-close-to",
                                      "cross"};
  const auto a = static_cast<std::size_t>(s.action());
  return std::string(a < 5 ? kVerb[a] : "?") + " " + s.object_id();
}

std::vector<std::string> names(const msg::Plan& p) {
  std::vector<std::string> out;
  for (const auto& s : p.steps()) out.push_back(step_name(s));
  return out;
}

std::string numbers(const std::vector<std::uint32_t>& v) {
  std::string out;
  for (const auto n : v) out += (out.empty() ? "" : " ") + std::to_string(n);
  return out;
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : " / ") + s;
  return out;
}

const char* state_name(msg::MissionState s) {
  switch (s) {
    case msg::MISSION_IDLE:
      return "IDLE";
    case msg::MISSION_PLANNING:
      return "PLANNING";
    case msg::MISSION_EXECUTING:
      return "EXECUTING";
    case msg::MISSION_ARRIVED:
      return "ARRIVED";
    case msg::MISSION_FAILED:
      return "FAILED";
    case msg::MISSION_CANCELLED:
      return "CANCELLED";
    case msg::MISSION_PAUSED:
      return "PAUSED";
  }
  return "?";
}

// One clause's setting: the map, the double, the target started on them.
struct Bench {
  Bench(ClauseRun& r, Level l, FakeRobots::Protocol protocol = FakeRobots::Protocol::kLegacy)
      : run(r), level(l), fake(r.domain(), l, protocol) {}
  ClauseRun& run;
  Level level;
  MapFile map;
  FakeRobots fake;
  Check& c() { return run.check(); }

  // Starts the target on the map with `args` and waits until it matches
  // every topic of the contract the double plays, then 1 s more: a reader
  // on another DDS implementation may not yet know a writer that reports it
  // matched (docs/conformance.md), and the robots' states are volatile.
  void start(const std::vector<std::string>& args = {}) {
    std::vector<std::string> all{"--map", map.path()};
    all.insert(all.end(), args.begin(), args.end());
    run.start_and_match(
        all, [this](std::chrono::milliseconds poll) { return fake.wait_matched(poll); },
        [this] { return fake.endpoint_report(); }, kMatchTimeout);
  }

  // The target's status, `what` when it has not ended (a require).
  msg::MissionStatus ended(const std::string& robot, std::chrono::milliseconds timeout,
                           std::chrono::milliseconds period = 20ms) {
    const bool done = fake.run_until([&] { return fake.ended(robot); }, timeout, period);
    const auto last = fake.last_status(robot);
    c().require(done, fmt::format("{}'s mission did not end within {} s (last status: {})", robot,
                                  timeout.count() / 1000,
                                  last ? std::string(state_name(last->state())) + " " + last->reason().c_str()
                                       : std::string("none")));
    return *last;
  }

  std::vector<msg::Plan> plans(const std::string& robot) {
    std::lock_guard lock(fake.mutex);
    return fake.plans[robot];
  }
  std::vector<msg::MissionStatus> statuses(const std::string& robot) {
    std::lock_guard lock(fake.mutex);
    return fake.statuses[robot];
  }
  std::vector<msg::StepStatus> steps(const std::string& robot) {
    std::lock_guard lock(fake.mutex);
    return fake.steps[robot];
  }
  std::vector<msg::LocalGoal> goals(const std::string& robot) {
    std::lock_guard lock(fake.mutex);
    return fake.goals[robot];
  }
};

double distance(const FakeRobots::Pose& p, const Place& q) {
  return std::hypot(p.x - q.x, p.y - q.y);
}

// ---- Missions: the whole planner and the topological level ----------------

// A mission that ended ARRIVED: the statuses on the way, the plan along the
// map's route, the robot's own pose at the goal when ARRIVED came.
void check_arrival(Bench& b, const std::string& robot, std::uint32_t request,
                   const std::vector<std::string>& route, const Place& goal, const std::string& goal_sector) {
  auto& c = b.c();
  const auto statuses = b.statuses(robot);
  const auto& last = statuses.back();
  c.require(last.state() == msg::MISSION_ARRIVED,
            fmt::format("{}'s mission ended {} ({}), not ARRIVED", robot, state_name(last.state()),
                        last.reason().c_str()));
  c.expect(last.request_id() == request,
           fmt::format("{}: MISSION_ARRIVED names request {}, not {}", robot, last.request_id(), request));
  c.expect(std::abs(last.progress() - 1.0) < 1e-6,
           fmt::format("{}: progress {} at arrival, not 1", robot, last.progress()));
  c.expect(last.current_sector() == goal_sector,
           fmt::format("{}: current_sector '{}' at arrival, not {}", robot, last.current_sector().c_str(),
                       goal_sector));
  double progress = 0.0;
  for (std::size_t i = 0; i + 1 < statuses.size(); ++i) {
    const auto& s = statuses[i];
    if (s.request_id() != request) continue;  // another request's (a durable older one)
    c.expect(s.state() == msg::MISSION_PLANNING || s.state() == msg::MISSION_EXECUTING,
             fmt::format("{}: a {} status before the arrival ({})", robot, state_name(s.state()),
                         s.reason().c_str()));
    c.expect(
        s.progress() >= progress - 1e-9 && s.progress() <= 1.0 + 1e-9,
        fmt::format("{}: progress went {} -> {} (must grow within [0, 1])", robot, progress, s.progress()));
    progress = s.progress();
  }
  {
    std::lock_guard lock(b.fake.mutex);
    const auto& poses = b.fake.poses_at_status[robot];
    if (!poses.empty()) {
      const double d = distance(poses.back(), goal);
      c.expect(
          d <= kArrival + 0.05,
          fmt::format("{}: MISSION_ARRIVED with the robot {:.2f} m from the goal (the arrival check: {} m)",
                      robot, d, kArrival));
    }
  }
  const auto plans = b.plans(robot);
  c.require(!plans.empty(), fmt::format("{}: no plan on fzm/mission/plan", robot));
  const auto& p = plans.front();
  c.expect(names(p) == route,
           fmt::format("{}: plan '{}', the map's route is '{}'", robot, joined(names(p)), joined(route)));
  c.expect(p.request_id() == request && p.revision() >= 1,
           fmt::format("{}: plan names request {} revision {}", robot, p.request_id(), p.revision()));
  c.expect(p.epoch() == last.epoch(),
           fmt::format("{}: the plan's epoch {} is not the status's {}", robot, p.epoch(), last.epoch()));
  double sum = 0.0;
  for (const auto& s : p.steps()) sum += s.cost_m();
  c.expect(p.total_cost_m() > 0.0 && std::abs(sum - p.total_cost_m()) < 1e-6,
           fmt::format("{}: steps' cost_m add up to {}, total_cost_m {}", robot, sum, p.total_cost_m()));
  if (!p.steps().empty()) {
    const auto& t = p.steps().back().target();
    c.expect(std::hypot(t.x_m() - goal.x, t.y_m() - goal.y) < 1e-6,
             fmt::format("{}: the last step's target ({}, {}) is not the goal", robot, t.x_m(), t.y_m()));
  }
  c.note(fmt::format("{}: plan '{}', {} status(es), arrived", robot, joined(names(p)), statuses.size()));
}

// Local goals of a whole planner: increasing ids, via points without a
// stop, the last one the mission's goal, stopping there.
void check_goals(Bench& b, const std::string& robot, const Place& goal) {
  auto& c = b.c();
  const auto goals = b.goals(robot);
  c.require(!goals.empty(), fmt::format("{}: no fzm/nav/local_goal", robot));
  for (std::size_t i = 1; i < goals.size(); ++i)
    c.expect(goals[i].goal_id() > goals[i - 1].goal_id(),
             fmt::format("{}: goal_id {} after {} (must increase)", robot, goals[i].goal_id(),
                         goals[i - 1].goal_id()));
  for (std::size_t i = 0; i + 1 < goals.size(); ++i)
    c.expect(!goals[i].stop_at_goal(), fmt::format("{}: via goal {} stops at it", robot, goals[i].goal_id()));
  const auto& g = goals.back();
  c.expect(g.stop_at_goal() && g.active(), fmt::format("{}: the last goal does not stop at it", robot));
  c.expect(std::hypot(g.position().x_m() - goal.x, g.position().y_m() - goal.y) < kArrival,
           fmt::format("{}: the last goal ({:.2f}, {:.2f}) is not the mission's goal", robot,
                       g.position().x_m(), g.position().y_m()));
  c.note(fmt::format("{}: {} local goal(s)", robot, goals.size()));
}

// The pace of the double: a whole planner's robots move 0.05 m a tick; the
// topological level's fake geometric level takes four ticks a step.
std::chrono::milliseconds pace(Level level) {
  return level == Level::kTopological ? 50ms : 2ms;
}

void plans_and_arrives(ClauseRun& run, Level level) {
  Bench b(run, level);
  b.fake.add_robot("r1", kStartR1.x, kStartR1.y, 0.0);
  b.start();
  b.fake.tick();  // a pose before the request
  b.fake.request("r1", 1, "R2/desk");
  b.ended("r1", kMission, pace(level));
  check_arrival(b, "r1", 1, kRouteToDesk, kDesk, "R2");
  if (level == Level::kBoth) check_goals(b, "r1", kDesk);
  std::lock_guard lock(b.fake.mutex);
  b.c().expect(b.fake.map.has_value(), "no fzm/map/topological (latched, written at start)");
  if (b.fake.map) {
    std::vector<std::string> ids;
    for (const auto& s : b.fake.map->sectors()) ids.push_back(s.id());
    std::sort(ids.begin(), ids.end());
    b.c().expect(ids == std::vector<std::string>{"C1", "R1", "R2"} && b.fake.map->gateways().size() == 3,
                 "fzm/map/topological is not the map given (sectors C1, R1, R2; 3 gateways)");
  }
}

void two_robots(ClauseRun& run, Level level) {
  Bench b(run, level);
  b.fake.add_robot("r1", kStartR1.x, kStartR1.y, 0.0);
  b.fake.add_robot("r2", kStartR2.x, kStartR2.y, std::numbers::pi);
  b.start();
  b.fake.tick();
  b.fake.request("r1", 1, "R2/desk");
  b.fake.request("r2", 1, "R1/shelf");
  const bool done =
      b.fake.run_until([&] { return b.fake.ended("r1") && b.fake.ended("r2"); }, kMission, pace(level));
  b.c().require(done, "the two missions did not both end within 30 s");
  check_arrival(b, "r1", 1, kRouteToDesk, kDesk, "R2");
  check_arrival(b, "r2", 1, kRouteToShelf, kShelf, "R1");
}

void unknown_place_fails(ClauseRun& run, Level level) {
  Bench b(run, level);
  b.fake.add_robot("r1", kStartR1.x, kStartR1.y, 0.0);
  b.start();
  b.fake.tick();
  b.fake.request("r1", 4, "R2/sofa");
  const auto last = b.ended("r1", 20s, pace(level));
  auto& c = b.c();
  c.expect(
      last.state() == msg::MISSION_FAILED,
      fmt::format("a request for R2/sofa (no such place) ended {}, not FAILED", state_name(last.state())));
  c.expect(last.request_id() == 4u, fmt::format("the failure names request {}, not 4", last.request_id()));
  c.expect(last.reason().find("sofa") != std::string::npos,
           fmt::format("the reason '{}' does not name 'sofa'", last.reason().c_str()));
  for (const auto& p : b.plans("r1")) c.expect(p.steps().empty(), "a plan with steps for an unknown place");
  c.note("reason: " + last.reason());
}

void cancel_stops(ClauseRun& run, Level level) {
  Bench b(run, level);
  b.fake.add_robot("r1", kStartR1.x, kStartR1.y, 0.0);
  b.start();
  b.fake.tick();
  b.fake.request("r1", 1, "R2/desk");
  auto& c = b.c();
  const bool under_way = b.fake.run_until(
      [&] {
        return level == Level::kTopological ? b.fake.executing_step("r1") >= 1
                                            : distance(b.fake.pose("r1"), kStartR1) > 1.0;
      },
      kMission, pace(level));
  c.require(under_way, "the mission was not under way within 30 s");
  b.fake.request("r1", 2, "", true);
  const auto last = b.ended("r1", 20s, pace(level));
  c.expect(last.state() == msg::MISSION_CANCELLED,
           fmt::format("a cancel (request 2, cancel = true) ended the mission {}, not CANCELLED",
                       state_name(last.state())));
  if (level == Level::kBoth) {
    c.expect(b.fake.run_until(
                 [&] {
                   const auto goals = b.goals("r1");
                   return !goals.empty() && !goals.back().active();
                 },
                 5s, 20ms),
             "5 s after the cancel the newest local goal is still active");
    const auto at = b.fake.pose("r1");
    for (int i = 0; i < 50; ++i) b.fake.tick();
    c.expect(distance(b.fake.pose("r1"), {at.x, at.y}) < 1e-6, "the robot still moves after the cancel");
  } else {
    // A Plan with no steps means stop (docs/planner.md).
    c.require(b.fake.run_until(
                  [&] {
                    const auto p = b.plans("r1");
                    return !p.empty() && p.back().steps().empty();
                  },
                  5s, 20ms),
              "after the cancel no plan with no steps (stop) on fzm/mission/plan");
  }
}

void silence_pauses(ClauseRun& run, Level level) {
  Bench b(run, level);
  b.fake.add_robot("r1", kStartR1.x, kStartR1.y, 0.0);
  b.start();
  b.fake.tick();
  b.fake.request("r1", 1, "R2/desk");
  auto& c = b.c();
  const bool under_way = b.fake.run_until(
      [&] {
        return level == Level::kTopological ? b.fake.executing_step("r1") >= 2
                                            : distance(b.fake.pose("r1"), kStartR1) > 1.0;
      },
      kMission, pace(level));
  c.require(under_way, "the mission was not under way within 30 s");
  // Silence: no state, no clock.
  const auto t0 = std::chrono::steady_clock::now();
  const bool paused = fzm_wait([&] {
    const auto s = b.fake.last_status("r1");
    return s && s->state() == msg::MISSION_PAUSED;
  });
  const auto took =
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0);
  c.require(paused, "the simulator silent for 10 s: the mission was not MISSION_PAUSED");
  const auto reason = b.fake.last_status("r1")->reason();
  c.expect(!reason.empty(), "MISSION_PAUSED without a reason");
  c.note(fmt::format("paused {:.1f} s into the silence: {}", static_cast<double>(took.count()) / 1000.0,
                     reason));
  const auto before = b.statuses("r1").size();
  const auto last = b.ended("r1", kMission, pace(level));
  c.expect(last.state() == msg::MISSION_ARRIVED,
           fmt::format("after the simulator came back the mission ended {} ({})", state_name(last.state()),
                       last.reason().c_str()));
  const auto all = b.statuses("r1");
  bool resumed = false;
  for (std::size_t i = before; i < all.size(); ++i)
    resumed = resumed || all[i].state() == msg::MISSION_EXECUTING;
  c.expect(resumed || last.state() == msg::MISSION_ARRIVED,
           "not resumed (MISSION_EXECUTING) when the simulator came back");
}

// ---- The topological level alone -----------------------------------------

void blocked_step_replans(ClauseRun& run, Level level) {
  Bench b(run, level);
  b.fake.add_robot("r1", kStartR1.x, kStartR1.y, 0.0);
  b.start();
  b.fake.tick();  // a pose, no plan yet: nothing reported
  b.fake.request("r1", 1, "R2/desk");
  auto& c = b.c();
  c.require(fzm_wait([&] { return !b.plans("r1").empty(); }), "no plan within 10 s");
  const auto first = b.plans("r1").front();
  // The geometric level finds D3 closed at the first step.
  msg::StepStatus s;
  s.robot_id("r1");
  s.epoch(first.epoch());
  s.request_id(first.request_id());
  s.revision(first.revision());
  s.step_index(0);
  s.state(msg::STEP_BLOCKED);
  s.blocked_gateway("D3");
  s.reason("D3 is closed");
  s.sector("R1");
  s.pose().x_m(kStartR1.x);
  s.pose().y_m(kStartR1.y);
  b.fake.step_status(s);
  c.require(fzm_wait([&] {
              const auto p = b.plans("r1");
              return p.back().revision() > first.revision() || p.back().epoch() != first.epoch();
            }),
            "STEP_BLOCKED naming D3: no new plan (revision + 1) within 10 s");
  const auto replan = b.plans("r1").back();
  const auto status = b.fake.last_status("r1");
  c.require(
      !replan.steps().empty(),
      fmt::format("STEP_BLOCKED naming D3: a plan with no steps (stop) instead of a replan; the mission: {}",
                  status ? std::string(state_name(status->state())) + " " + status->reason() : "no status"));
  const auto steps = names(replan);
  const auto has = [&](const std::string& n) {
    return std::find(steps.begin(), steps.end(), n) != steps.end();
  };
  c.expect(
      replan.epoch() == first.epoch() && replan.request_id() == first.request_id() &&
          replan.revision() == first.revision() + 1,
      fmt::format("the replan is ({}, {}, {}), expected ({}, {}, {})", replan.epoch(), replan.request_id(),
                  replan.revision(), first.epoch(), first.request_id(), first.revision() + 1));
  c.expect(!has("cross D3") && has("cross D1") && has("cross D2") && has("follow-corridor C1"),
           "the replan '" + joined(steps) + "' does not go round D3 through D1, C1 and D2");
  bool listed = false;
  for (const auto& g : replan.blocked_gateways()) listed = listed || g == "D3";
  c.expect(listed, "the replan's blocked_gateways does not list D3");
  const auto last = b.ended("r1", kMission, pace(level));
  c.expect(
      last.state() == msg::MISSION_ARRIVED,
      fmt::format("the replanned mission ended {} ({})", state_name(last.state()), last.reason().c_str()));
  c.expect(last.replans() >= 1, "MissionStatus.replans is 0 after a replan");
  c.note("replan: " + joined(steps));
}

void restart_never_arrives_falsely(ClauseRun& run, Level level) {
  Bench b(run, level);
  b.fake.add_robot("r1", kStartR1.x, kStartR1.y, 0.0);
  b.start();
  b.fake.tick();
  b.fake.request("r1", 1, "R2/desk");
  auto& c = b.c();
  c.require(b.fake.run_until([&] { return b.fake.executing_step("r1") >= 3; }, kMission, pace(level)),
            "the mission did not reach its fourth step within 30 s");
  const auto old = b.fake.executing("r1");
  b.fake.hold_steps(true);  // the robot stays short of the goal until the new plan
  ::kill(run.child().pid(), SIGKILL);
  c.require(run.child().wait_for(10s).has_value(), "the target did not die of SIGKILL within 10 s");
  // A stale report of the old instance's plan, as a surviving geometric
  // level's writer may hold: its last step done, the robot not at the goal.
  msg::StepStatus stale;
  stale.robot_id("r1");
  stale.epoch(old->epoch());
  stale.request_id(old->request_id());
  stale.revision(old->revision());
  stale.step_index(static_cast<std::uint32_t>(old->steps().size() - 1));
  stale.state(msg::STEP_DONE);
  stale.sector("R2");
  const auto at = b.fake.pose("r1");
  stale.pose().x_m(at.x);
  stale.pose().y_m(at.y);
  b.fake.step_status(stale);
  const auto before = b.statuses("r1").size();
  run.start({"--map", b.map.path()});
  const bool replanned = b.fake.run_until(
      [&] {
        const auto e = b.fake.executing("r1");
        return e && e->epoch() > old->epoch();
      },
      kMatchTimeout, 20ms);
  c.require(replanned,
            fmt::format("no plan of a greater epoch than {} within 30 s of the restart", old->epoch()));
  b.fake.hold_steps(false);
  const auto last = b.ended("r1", kMission, pace(level));
  c.expect(last.state() == msg::MISSION_ARRIVED,
           fmt::format("after the restart the mission ended {} ({})", state_name(last.state()),
                       last.reason().c_str()));
  c.expect(last.epoch() > old->epoch(), "the arrival is not the restarted instance's (epoch)");
  std::lock_guard lock(b.fake.mutex);
  const auto& all = b.fake.statuses["r1"];
  const auto& poses = b.fake.poses_at_status["r1"];
  for (std::size_t i = before; i < all.size() && i < poses.size(); ++i)
    if (all[i].state() == msg::MISSION_ARRIVED)
      c.expect(
          distance(poses[i], kDesk) <= kArrival + 0.05,
          fmt::format("MISSION_ARRIVED with the robot {:.2f} m from the desk", distance(poses[i], kDesk)));
  c.note(fmt::format("epoch {} -> {}", old->epoch(), last.epoch()));
}

// ---- The geometric level alone -------------------------------------------

msg::PlanStep plan_step(msg::PlanAction action, const std::string& object, const std::string& sector,
                        double x, double y, double theta_deg, double cost) {
  msg::PlanStep s;
  s.action(action);
  s.object_id(object);
  s.sector(sector);
  s.target().x_m(x);
  s.target().y_m(y);
  s.target().theta_rad(theta_deg * std::numbers::pi / 180.0);
  s.cost_m(cost);
  return s;
}

// R1 to R2/desk through D3, as docs/planner.md's vocabulary makes it.
msg::Plan plan_to_desk(std::uint64_t epoch, std::uint32_t request, std::uint32_t revision) {
  msg::Plan p;
  p.robot_id("r1");
  p.epoch(epoch);
  p.request_id(request);
  p.revision(revision);
  p.steps().push_back(plan_step(msg::ACTION_TRAVERSE_ROOM, "R1", "R1", 4.0, 4.0, 0, 3.5));
  p.steps().push_back(plan_step(msg::ACTION_GET_CLOSE_TO, "D3", "R1", 4.5, 4.0, 0, 0.0));
  p.steps().push_back(plan_step(msg::ACTION_CROSS, "D3", "R2", 5.6, 4.0, 0, 0.0));
  p.steps().push_back(plan_step(msg::ACTION_TRAVERSE_ROOM, "R2", "R2", 7.5, 4.5, 0, 3.54));
  p.steps().push_back(plan_step(msg::ACTION_GET_CLOSE_TO, "desk", "R2", kDesk.x, kDesk.y, 0, 0.0));
  p.total_cost_m(7.04);
  return p;
}

bool last_step_done(Bench& b, std::uint64_t epoch) {
  for (const auto& s : b.steps("r1"))
    if (s.epoch() == epoch && s.step_index() == 4 && s.state() == msg::STEP_DONE) return true;
  return false;
}

void geometric_follows_the_plan(ClauseRun& run, Level level) {
  Bench b(run, level);
  b.fake.add_robot("r1", kStartR1.x, kStartR1.y, 0.0);
  b.start();
  b.fake.tick();
  b.fake.plan(plan_to_desk(7, 1, 1));
  auto& c = b.c();
  c.require(b.fake.run_until([&] { return last_step_done(b, 7); }, kMission),
            "the plan's last step (get-close-to desk) was not reported STEP_DONE within 30 s");
  const double d = distance(b.fake.pose("r1"), kDesk);
  c.expect(d <= kArrival,
           fmt::format("the last step reported done with the robot {:.2f} m from the desk", d));
  std::vector<std::uint32_t> done;
  for (const auto& s : b.steps("r1")) {
    c.expect(s.epoch() == 7 && s.request_id() == 1 && s.revision() == 1,
             fmt::format("a step status names plan ({}, {}, {}), not (7, 1, 1)", s.epoch(), s.request_id(),
                         s.revision()));
    c.expect(s.state() == msg::STEP_ACTIVE || s.state() == msg::STEP_DONE,
             fmt::format("step {} reported {} ({})", s.step_index(), static_cast<int>(s.state()),
                         s.reason().c_str()));
    c.expect(!s.sector().empty(), "a step status without the robot's sector");
    if (s.state() == msg::STEP_DONE) done.push_back(s.step_index());
  }
  c.expect(done == std::vector<std::uint32_t>{0, 1, 2, 3, 4},
           fmt::format("steps reported done: {} (expected 0 1 2 3 4, each once, in order)", numbers(done)));
  const auto steps = b.steps("r1");
  c.expect(!steps.empty() && steps.back().sector() == "R2", "the last report does not place the robot in R2");
  check_goals(b, "r1", kDesk);
}

void geometric_empty_plan_stops(ClauseRun& run, Level level) {
  Bench b(run, level);
  b.fake.add_robot("r1", kStartR1.x, kStartR1.y, 0.0);
  b.start();
  b.fake.tick();
  b.fake.plan(plan_to_desk(7, 1, 1));
  auto& c = b.c();
  c.require(b.fake.run_until([&] { return distance(b.fake.pose("r1"), kStartR1) > 1.0; }, kMission),
            "the robot was not sent on its way within 30 s");
  msg::Plan stop;
  stop.robot_id("r1");
  stop.epoch(7);
  stop.request_id(1);
  stop.revision(2);
  b.fake.plan(stop);
  c.require(b.fake.run_until(
                [&] {
                  const auto g = b.goals("r1");
                  return !g.empty() && !g.back().active();
                },
                10s),
            "a plan with no steps: no local goal with active = false within 10 s");
  const auto at = b.fake.pose("r1");
  for (int i = 0; i < 50; ++i) b.fake.tick();
  c.expect(distance(b.fake.pose("r1"), {at.x, at.y}) < 1e-6, "the robot still moves after the empty plan");
}

void geometric_epochs(ClauseRun& run, Level level) {
  Bench b(run, level);
  b.fake.add_robot("r1", kStartR1.x, kStartR1.y, 0.0);
  b.start();
  b.fake.tick();
  b.fake.plan(plan_to_desk(100, 1, 3));
  auto& c = b.c();
  const auto named = [&](std::uint64_t epoch) {
    for (const auto& s : b.steps("r1"))
      if (s.epoch() == epoch) return true;
    return false;
  };
  c.require(b.fake.run_until([&] { return named(100); }, 10s),
            "plan of epoch 100: no step status within 10 s");
  b.fake.plan(plan_to_desk(50, 9, 1));  // an older instance's
  b.fake.run_until([] { return false; }, 1s);
  c.expect(!named(50), "a plan of an older epoch (50 after 100) was taken");
  b.fake.plan(plan_to_desk(200, 1, 1));  // a restarted instance's: its revisions start again
  c.expect(b.fake.run_until([&] { return named(200); }, 10s),
           "a plan of a newer epoch (200, revision 1 after 100's revision 3) was not taken within 10 s");
  c.expect(b.fake.run_until([&] { return last_step_done(b, 200); }, kMission),
           "the newer epoch's plan was not followed to its last step");
}

void geometric_closed_door_blocks(ClauseRun& run, Level level) {
  Bench b(run, level);
  b.fake.add_robot("r1", kStartR1.x, kStartR1.y, 0.0);
  b.start();
  b.fake.set_gateway("D3", true);
  b.fake.tick();
  b.fake.plan(plan_to_desk(7, 1, 1));
  auto& c = b.c();
  c.require(b.fake.run_until([&] { return !b.steps("r1").empty(); }, 10s), "no step status within 10 s");
  b.fake.set_gateway("D3", false);
  const auto blocked = [&]() -> std::optional<msg::StepStatus> {
    for (const auto& s : b.steps("r1"))
      if (s.state() == msg::STEP_BLOCKED) return s;
    return std::nullopt;
  };
  c.require(
      b.fake.run_until([&] { return blocked().has_value(); }, 5s, 20ms),
      "D3 closed on fzm/sim/world ahead on the route: no STEP_BLOCKED within 5 s (the contract: at once)");
  const auto s = *blocked();
  c.expect(s.blocked_gateway() == "D3",
           fmt::format("STEP_BLOCKED names gateway '{}', not D3", s.blocked_gateway().c_str()));
  c.expect(s.epoch() == 7 && s.request_id() == 1 && s.revision() == 1, "STEP_BLOCKED does not name the plan");
  c.expect(s.sector() == "R1",
           fmt::format("STEP_BLOCKED places the robot in '{}', not R1", s.sector().c_str()));
  c.note(fmt::format("step {} blocked: {}", s.step_index(), s.reason().c_str()));
}

void geometric_restart_resumes(ClauseRun& run, Level level) {
  Bench b(run, level);
  b.fake.add_robot("r1", kStartR1.x, kStartR1.y, 0.0);
  b.start();
  b.fake.tick();
  b.fake.plan(plan_to_desk(7, 1, 1));
  auto& c = b.c();
  c.require(b.fake.run_until([&] { return b.fake.pose("r1").x > 6.0; }, kMission),
            "the robot did not get into R2 within 30 s");
  ::kill(run.child().pid(), SIGKILL);
  c.require(run.child().wait_for(10s).has_value(), "the target did not die of SIGKILL within 10 s");
  const auto before = b.steps("r1").size();
  run.start({"--map", b.map.path()});
  // Slowly while the new instance discovers the double.
  c.require(b.fake.run_until([&] { return b.steps("r1").size() > before; }, kMatchTimeout, 20ms),
            "the restarted target reported no step within 30 s");
  c.require(b.fake.run_until([&] { return b.steps("r1").size() > before && last_step_done(b, 7); }, kMission),
            "after the restart the last step was not reported done within 30 s");
  const auto steps = b.steps("r1");
  for (std::size_t i = before; i < steps.size(); ++i)
    c.expect(steps[i].step_index() >= 3,
             fmt::format("after the restart, with the robot in R2: step {} reported ({})",
                         steps[i].step_index(), steps[i].reason().c_str()));
  const double d = distance(b.fake.pose("r1"), kDesk);
  c.expect(d <= kArrival,
           fmt::format("the last step reported done with the robot {:.2f} m from the desk", d));
}

// ---- Every level ----------------------------------------------------------

const char* lockstep_name(Level) {
  return "planner";
}

void lockstep_acks(ClauseRun& run, Level level) {
  Bench b(run, level, FakeRobots::Protocol::kLockstep);
  b.fake.add_robot("r1", kStartR1.x, kStartR1.y, 0.0);
  b.start({"--lockstep-name", lockstep_name(level)});
  auto& c = b.c();
  // Stamped step 0, as fzm-sim stamps a scenario's goals.
  if (level == Level::kGeometric)
    b.fake.plan(plan_to_desk(1, 1, 1));
  else
    b.fake.request("r1", 1, "R2/desk");
  const std::string name = lockstep_name(level);
  const std::string_view out_topic =
      level == Level::kGeometric ? dds::topics::kLocalGoal.spec.name : dds::topics::kMissionStatus.spec.name;
  bool listed = false;
  constexpr std::uint64_t kSteps = 10;
  for (std::uint64_t k = 0; k < kSteps; ++k) {
    c.require(b.fake.lockstep_step(k, 10s),
              fmt::format("step {}: no StepAck from '{}' within 10 s", k, name));
    std::lock_guard lock(b.fake.mutex);
    for (const auto& a : b.fake.acks[{name, k}])
      for (const auto& m : a.outputs())
        listed = listed || (m.topic().to_string() == out_topic && m.key().to_string() == "r1");
  }
  c.expect(listed,
           fmt::format("no StepAck of steps 0..{} lists an output on {} for r1", kSteps - 1, out_topic));
  std::lock_guard lock(b.fake.mutex);
  if (level == Level::kGeometric) {
    const auto& goals = b.fake.goals["r1"];
    c.expect(!goals.empty() && goals.front().origin().writer().to_string() == name,
             fmt::format("the local goals are not stamped by '{}'", name));
  } else {
    const auto& st = b.fake.statuses["r1"];
    c.expect(!st.empty() && st.back().origin().writer().to_string() == name,
             fmt::format("the mission status is not stamped by '{}'", name));
  }
  c.note(fmt::format("{} lockstep steps acknowledged by '{}'", kSteps, name));
}

void exits_when_the_clock_ends(ClauseRun& run, Level level) {
  Bench b(run, level);
  b.fake.add_robot("r1", kStartR1.x, kStartR1.y, 0.0);
  b.start({"--exit-on-clock-end"});
  b.fake.tick();
  b.fake.clock(3, false);
  run.require_exit(15s, "a clock with running = false (--exit-on-clock-end)");
}

void exits_when_the_simulator_is_gone(ClauseRun& run, Level level) {
  Bench b(run, level);
  b.fake.add_robot("r1", kStartR1.x, kStartR1.y, 0.0);
  b.start({"--exit-on-clock-end"});
  for (int i = 0; i < 25; ++i) {  // 0.5 s of a live simulator, then silence
    b.fake.tick();
    std::this_thread::sleep_for(20ms);
  }
  run.require_exit(15s, "the simulator's silence (--exit-on-clock-end)", 3);
}

void stops_on_sigterm(ClauseRun& run, Level level) {
  Bench b(run, level);
  b.start();
  run.child().signal_group(SIGTERM);
  run.require_exit(5s, "SIGTERM");
}

void heartbeat(ClauseRun& run, Level level) {
  Bench b(run, level);
  b.start();
  const auto names = [&] {
    std::lock_guard lock(b.fake.mutex);
    return b.fake.heartbeats;
  };
  b.fake.run_until([&] { return !names().empty(); }, 5s, 20ms);
  b.c().expect(!names().empty(), "no fzm/system/heartbeat within 5 s (the contract: 2 Hz)");
  for (const auto& n : names()) b.c().note("heartbeat from '" + n + "'");
}

Clause clause(std::string id, std::string contract, void (*f)(ClauseRun&, Level), Level level) {
  return {std::move(id), std::move(contract), [f, level](ClauseRun& run) { f(run, level); }};
}

// What every level shares.
void add_process_clauses(std::vector<Clause>& out, Level level) {
  out.push_back(
      clause("lockstep.ack",
             "--lockstep-name NAME: each step of a lockstep clock is acknowledged on fzm/sim/step_ack "
             "by NAME, listing its outputs, which it stamps",
             lockstep_acks, level));
  out.push_back(clause("exit.clock-end",
                       "--exit-on-clock-end: the clock's running = false ends the process with status 0",
                       exits_when_the_clock_ends, level));
  out.push_back(
      clause("exit.sigterm", "SIGTERM ends the process with status 0 within 5 s", stops_on_sigterm, level));
  out.push_back(clause("heartbeat", "fzm/system/heartbeat at 2 Hz", heartbeat, level));
}

// What the whole planner and the topological level share.
void add_mission_clauses(std::vector<Clause>& out, Level level) {
  out.push_back(
      clause("mission.plans-and-arrives",
             "a request gets a plan along the map's route (docs/planner.md's vocabulary) and mission "
             "statuses PLANNING/EXECUTING to ARRIVED, progress growing to 1, with the robot's own pose "
             "at the goal",
             plans_and_arrives, level));
  out.push_back(clause("mission.unknown-place",
                       "a request for a place the map does not have: MISSION_FAILED, the reason naming it",
                       unknown_place_fails, level));
  out.push_back(clause("mission.cancel",
                       level == Level::kBoth
                           ? "cancel = true: MISSION_CANCELLED, an inactive local goal, the robot "
                             "stops"
                           : "cancel = true: MISSION_CANCELLED and a plan with no steps (stop)",
                       cancel_stops, level));
  if (level == Level::kBoth)
    out.push_back(clause("mission.two-robots", "two robots' requests at once: each gets its plan and arrives",
                         two_robots, level));
  out.push_back(
      clause("silence.pauses",
             "no clock and no state for sim_silence_s (1.5 s, wall clock): MISSION_PAUSED with a reason; "
             "resumed when the simulator is back",
             silence_pauses, level));
}

}  // namespace

std::vector<Clause> planner_clauses() {
  std::vector<Clause> out;
  add_mission_clauses(out, Level::kBoth);
  add_process_clauses(out, Level::kBoth);
  out.push_back(
      clause("exit.simulator-gone",
             "--exit-on-clock-end: the simulator, once heard, silent for sim_exit_after_s (5 s): exit "
             "status 3",
             exits_when_the_simulator_is_gone, Level::kBoth));
  return out;
}

std::vector<Clause> topological_planner_clauses() {
  std::vector<Clause> out;
  add_mission_clauses(out, Level::kTopological);
  out.push_back(
      clause("steps.blocked-replans",
             "STEP_BLOCKED naming a gateway: a new plan (same epoch and request, revision + 1) round it, "
             "listing it in blocked_gateways; MissionStatus.replans counts it",
             blocked_step_replans, Level::kTopological));
  out.push_back(
      clause("restart.no-false-arrival",
             "killed and started again: plans under a greater epoch, ignores the older epoch's step "
             "reports, arrives only with the robot at the goal",
             restart_never_arrives_falsely, Level::kTopological));
  add_process_clauses(out, Level::kTopological);
  return out;
}

std::vector<Clause> geometric_planner_clauses() {
  std::vector<Clause> out;
  const auto g = Level::kGeometric;
  out.push_back(
      clause("plan.followed",
             "a plan's steps become local goals (odometry frame, increasing ids, only the last stops) "
             "and step statuses naming the plan, each step done in order, the last at the goal",
             geometric_follows_the_plan, g));
  out.push_back(clause("plan.empty-stops", "a plan with no steps: a local goal with active = false",
                       geometric_empty_plan_stops, g));
  out.push_back(
      clause("plan.epochs",
             "a plan of an older epoch is ignored; one of a newer epoch is taken whatever its revision",
             geometric_epochs, g));
  out.push_back(
      clause("door.closed-blocks",
             "a door of the route closed on fzm/sim/world: STEP_BLOCKED naming it, in the robot's sector",
             geometric_closed_door_blocks, g));
  out.push_back(clause("restart.resumes",
                       "killed and started again with the robot in a later step's sector: resumes there (no "
                       "earlier step reported), the last step done only at the goal",
                       geometric_restart_resumes, g));
  add_process_clauses(out, g);
  return out;
}

}  // namespace fzm::conform
