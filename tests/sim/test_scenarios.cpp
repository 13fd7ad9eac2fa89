// The shipped scenario files: every one loads, and the chapter's
// constellations genuinely test avoidance — the straight path collides —
// while staying feasible: a collision-free path with a margin exists
// (searched on a grid of joint angles or positions).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <queue>
#include <set>

#include "fzm/sim/loader.hpp"
#include "fzm/sim/simulation.hpp"

namespace fzm::sim {
namespace {

namespace fs = std::filesystem;
const fs::path kScenarios = fs::path(FZM_SOURCE_DIR) / "scenarios";

std::vector<fs::path> scenario_files() {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(kScenarios)) {
    if (e.path().extension() != ".yaml") continue;
    const auto name = e.path().filename().string();
    if (name == "world.yaml" || name == "map.yaml")
      continue;  // worlds load through scenarios; maps are the planner's
    out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Scenarios, EveryFileLoads) {
  const auto files = scenario_files();
  EXPECT_GE(files.size(), 13u);
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    Scenario sc;
    ASSERT_NO_THROW(sc = load_scenario_file(f.string()));
    EXPECT_FALSE(sc.goals.empty());
    EXPECT_FALSE(sc.processes.empty());
    EXPECT_FALSE(sc.wait_robots.empty() && sc.wait_arms.empty());
    Simulation sim(sc);
    EXPECT_TRUE(sim.initial_events().empty()) << "starts in contact";
  }
  EXPECT_NO_THROW(load_world_file((kScenarios / "office" / "world.yaml").string()));
}

// ------------------------------------------------------------ arm

// Smallest clearance of any link at configuration q (negative: contact).
double arm_clearance(Simulation& sim, const std::vector<double>& q) {
  sim.place_arm(0, q);
  double worst = 1e9;
  for (const auto& link : sim.proximity(0)) {
    if (!link.contacts.empty()) return -1.0;
    if (link.left_detected) worst = std::min(worst, -link.left_m);
    if (link.right_detected) worst = std::min(worst, link.right_m);
  }
  return worst;
}

bool straight_joint_path_collides(Simulation& sim, const std::vector<double>& a,
                                  const std::vector<double>& b) {
  for (int i = 0; i <= 400; ++i) {
    std::vector<double> q(a.size());
    for (std::size_t j = 0; j < q.size(); ++j) q[j] = a[j] + (b[j] - a[j]) * i / 400.0;
    if (arm_clearance(sim, q) < 0.0) return true;
  }
  return false;
}

// Breadth-first search over (q1, q2) in 3-degree cells, tool joint at 0.
bool joint_grid_path_exists(Simulation& sim, const std::vector<double>& a, const std::vector<double>& b,
                            double margin) {
  const auto& spec = sim.arms()[0].spec();
  const double step = geometry::deg2rad(3.0);
  auto index = [&](double q, std::size_t j) {
    return static_cast<int>(std::lround((q - spec.joint_min_rad[j]) / step));
  };
  const int n1 = index(spec.joint_max_rad[0], 0), n2 = index(spec.joint_max_rad[1], 1);
  auto angle = [&](int i, std::size_t j) { return spec.joint_min_rad[j] + i * step; };
  const std::pair<int, int> start{index(a[0], 0), index(a[1], 1)}, goal{index(b[0], 0), index(b[1], 1)};
  std::set<std::pair<int, int>> seen{start};
  std::queue<std::pair<int, int>> open;
  open.push(start);
  while (!open.empty()) {
    const auto [i, k] = open.front();
    open.pop();
    if (std::make_pair(i, k) == goal) return true;
    for (auto [di, dk] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
      const std::pair<int, int> next{i + di, k + dk};
      if (next.first < 0 || next.first > n1 || next.second < 0 || next.second > n2 || seen.count(next))
        continue;
      seen.insert(next);
      if (arm_clearance(sim, {angle(next.first, 0), angle(next.second, 1), 0.0}) < margin) continue;
      open.push(next);
    }
  }
  return false;
}

class ArmConstellation : public ::testing::TestWithParam<const char*> {};

TEST_P(ArmConstellation, StraightPathCollidesButAPathWithMarginExists) {
  auto sc = load_scenario_file((kScenarios / "arm" / GetParam()).string());
  const auto start = sc.world.arms[0].start_rad;
  const auto target = std::get<ArmGoal>(sc.goals.at(0)).joints_rad;
  Simulation sim(std::move(sc));
  EXPECT_GT(arm_clearance(sim, start), 0.05);
  EXPECT_GT(arm_clearance(sim, target), 0.05);
  EXPECT_TRUE(straight_joint_path_collides(sim, start, target));
  EXPECT_TRUE(joint_grid_path_exists(sim, start, target, 0.04));
}

INSTANTIATE_TEST_SUITE_P(Adept, ArmConstellation,
                         ::testing::Values("adept_a.yaml", "adept_b.yaml", "adept_c.yaml"));

TEST(ArmMoving, TheMovingPostCrossesTheStraightPath) {
  auto sc = load_scenario_file((kScenarios / "arm" / "adept_moving.yaml").string());
  const auto start = sc.world.arms[0].start_rad;
  const auto target = std::get<ArmGoal>(sc.goals.at(0)).joints_rad;
  Simulation sim(std::move(sc));
  // Without it, the straight path is free; at some moment of its cycle the
  // post blocks it.
  bool blocked = false;
  for (int k = 0; k < 900 && !blocked; k += 30) {
    while (sim.step() < static_cast<std::uint64_t>(k)) sim.advance();
    blocked = straight_joint_path_collides(sim, start, target);
  }
  EXPECT_TRUE(blocked);
}

// ------------------------------------------------------------ mobile

struct Grid {
  double x0, y0, cell;
  int nx, ny;
};

// Poses where the robot, grown by `margin`, touches nothing static.
class FreeSpace {
 public:
  FreeSpace(Scenario sc, double margin) {
    sc.world.moving_obstacles.clear();
    for (auto& r : sc.world.robots) r.radius_m += margin;
    for (const auto& e : sc.events) {
      if (std::holds_alternative<AddObstacle>(e.change) && e.at_step == 0) {
        sc.world.obstacles.push_back(std::get<AddObstacle>(e.change).obstacle);
      }
    }
    sc.events.clear();
    sim_ = std::make_unique<Simulation>(std::move(sc));
  }
  Simulation& sim() { return *sim_; }
  bool free(Vec2 p) {
    sim_->place_robot(0, {p.x, p.y, 0.0});
    return sim_->model().contacts("robot/" + sim_->robots()[0].spec().id).empty();
  }
  bool segment_free(Vec2 a, Vec2 b) {
    const int n = static_cast<int>(norm(b - a) / 0.02) + 1;
    for (int i = 0; i <= n; ++i) {
      if (!free(a + (b - a) * (static_cast<double>(i) / n))) return false;
    }
    return true;
  }
  bool path_exists(Vec2 a, Vec2 b, double cell) {
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (const Body* body : sim_->model().bodies()) {
      x0 = std::min(x0, body->pose.x);
      y0 = std::min(y0, body->pose.y);
      x1 = std::max(x1, body->pose.x);
      y1 = std::max(y1, body->pose.y);
    }
    auto key = [&](Vec2 p) {
      return std::pair{static_cast<int>(std::lround((p.x - x0) / cell)),
                       static_cast<int>(std::lround((p.y - y0) / cell))};
    };
    auto at = [&](std::pair<int, int> k) { return Vec2{x0 + k.first * cell, y0 + k.second * cell}; };
    const auto start = key(a), goal = key(b);
    std::set<std::pair<int, int>> seen{start};
    std::queue<std::pair<int, int>> open;
    open.push(start);
    while (!open.empty()) {
      const auto k = open.front();
      open.pop();
      if (std::abs(k.first - goal.first) <= 1 && std::abs(k.second - goal.second) <= 1) return true;
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          const std::pair<int, int> n{k.first + dx, k.second + dy};
          const Vec2 p = at(n);
          if (p.x < x0 || p.x > x1 || p.y < y0 || p.y > y1 || seen.count(n)) continue;
          seen.insert(n);
          if (free(p)) open.push(n);
        }
      }
    }
    return false;
  }

 private:
  std::unique_ptr<Simulation> sim_;
};

Vec2 goal_of(const Scenario& sc) {
  const auto& g = sc.goals.at(0);
  if (const auto* rg = std::get_if<RobotGoal>(&g)) return rg->position;
  const auto& place = std::get<MissionGoal>(g).place;
  return sc.world.find_place(place.substr(place.rfind('/') + 1))->pose.position();
}

class RobuterScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(RobuterScenario, StraightPathBlockedButAPathWithMarginExists) {
  auto sc = load_scenario_file((kScenarios / GetParam()).string());
  const Vec2 start = sc.world.robots[0].start.position(), goal = goal_of(sc);
  FreeSpace space(sc, 0.15);
  EXPECT_TRUE(space.free(start));
  EXPECT_TRUE(space.free(goal));
  if (std::string(GetParam()).find("local_d") == std::string::npos) {
    FreeSpace bare(sc, 0.0);
    EXPECT_FALSE(bare.segment_free(start, goal)) << "nothing to avoid on the straight line";
  }
  EXPECT_TRUE(space.path_exists(start, goal, 0.1));
}

INSTANTIATE_TEST_SUITE_P(Local, RobuterScenario,
                         ::testing::Values("robuter/local_a.yaml", "robuter/local_b.yaml",
                                           "robuter/local_c.yaml", "robuter/local_d.yaml", "office/exp1.yaml",
                                           "office/exp2.yaml", "office/exp3.yaml", "office/exp4.yaml"));

TEST(RobuterMoving, ObstaclesCrossTheStraightPath) {
  auto sc = load_scenario_file((kScenarios / "robuter" / "local_d.yaml").string());
  const Vec2 start = sc.world.robots[0].start.position(), goal = goal_of(sc);
  for (const auto& m : sc.world.moving_obstacles) {
    bool crosses = false;
    for (double t = 0; t < 60 && !crosses; t += 0.1) {
      const Vec2 p = m.position_at(t);
      const double along =
          std::clamp(dot(p - start, goal - start) / dot(goal - start, goal - start), 0.0, 1.0);
      crosses = norm(start + (goal - start) * along - p) < m.shape.bounding_radius() + 0.35;
    }
    EXPECT_TRUE(crosses) << m.id;
  }
}

TEST(Office, ClosingD7LeavesTheLongerRoute) {
  auto sc = load_scenario_file((kScenarios / "office" / "d7_closed.yaml").string());
  const Vec2 start = sc.world.robots[0].start.position(), goal = goal_of(sc);
  FreeSpace space(sc, 0.1);
  ASSERT_FALSE(space.sim().apply(CloseGateway{"D7"}));
  EXPECT_TRUE(space.path_exists(start, goal, 0.1));
  for (const char* d : {"D6", "D5"}) ASSERT_FALSE(space.sim().apply(CloseGateway{d}));
  EXPECT_FALSE(space.path_exists(start, goal, 0.1));  // R4 cut off
}

}  // namespace
}  // namespace fzm::sim
