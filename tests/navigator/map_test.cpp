// The escape's short-term map and its planner without DDS: the sensor model
// (log-odds of a hit, a miss, clamping), joined returns, the rolling window,
// the distance transform against brute force, A* costs and paths, and the
// "plan" behaviour on a hand-built scene — each against values worked out
// by hand in the comments.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <thread>
#include <vector>

#include "fzm/navigator/grid_planner.hpp"
#include "fzm/navigator/navigator.hpp"
#include "fzm/navigator/occupancy_memory.hpp"
#include "fzm/navigator/planned_escape.hpp"
#include "test_models.hpp"

namespace fzm::navigator {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr float kInfF = std::numeric_limits<float>::infinity();
constexpr float kNaNF = std::numeric_limits<float>::quiet_NaN();

ScanView beams(const std::vector<float>& r, double angle_min, double increment) {
  ScanView s;
  s.angle_min_rad = angle_min;
  s.angle_increment_rad = increment;
  s.range_min_m = 0.02;
  s.range_max_m = 2.0;
  s.ranges_m = r;
  return s;
}

OccupancyParams tenth(double window_m = 4.0) {
  OccupancyParams p;
  p.resolution_m = 0.1;
  p.window_m = window_m;
  return p;
}

// ------------------------------------------------------------ the sensor model

// Robot at (0.02, 0.05) facing +x, ring 0.35 m, one beam reading 1.0 m: the
// sensor sits at x 0.37 (cell 3), the return at x 1.37 (cell 13). Cells 3..12
// had one miss (log(0.4/0.6) = -0.405), cell 13 one hit (log(0.7/0.3) =
// 0.847), cell 14 nothing.
TEST(NavOccupancy, ABeamMarksItsReturnAndClearsTheWay) {
  OccupancyMemory m(tenth());
  const std::vector<float> r{1.0f};
  m.insert(beams(r, 0.0, 1.0), 0.02, 0.05, 0.0, 0.35);
  ASSERT_TRUE(m.anchored());
  for (double x = 0.35; x < 1.3; x += 0.1) {
    EXPECT_NEAR(m.log_odds(m.cell_of(x, 0.05)), -0.405, 1e-6) << x;
    EXPECT_FALSE(m.occupied(m.cell_of(x, 0.05)));
  }
  EXPECT_NEAR(m.log_odds(m.cell_of(1.37, 0.05)), 0.847, 1e-6);
  EXPECT_TRUE(m.occupied(m.cell_of(1.37, 0.05)));
  EXPECT_EQ(m.log_odds(m.cell_of(1.45, 0.05)), 0.0);
  EXPECT_EQ(m.log_odds(m.cell_of(0.25, 0.05)), 0.0);  // inside the ring: not swept
}

// No return within range (+inf): misses out to range_max (2 m: x 2.37,
// cell 23, included); NaN: nothing at all.
TEST(NavOccupancy, NoReturnClearsToTheRangeAndNaNIsSkipped) {
  OccupancyMemory m(tenth(6.0));
  std::vector<float> r{kInfF, kNaNF};
  m.insert(beams(r, 0.0, kPi), 0.02, 0.05, 0.0, 0.35);  // beam 1 points to -x
  EXPECT_NEAR(m.log_odds(m.cell_of(2.35, 0.05)), -0.405, 1e-6);
  EXPECT_EQ(m.log_odds(m.cell_of(2.45, 0.05)), 0.0);
  EXPECT_EQ(m.log_odds(m.cell_of(-1.0, 0.05)), 0.0);
}

// max_range 1.5 m: a return at 2.0 m is not marked, and the beam is traced
// as a miss out to 1.5 m only (sensor at x 0.37: cells up to x 1.87).
TEST(NavOccupancy, ReturnsBeyondTheMaxRangeAreNotMapped) {
  OccupancyParams p = tenth(6.0);
  p.max_range_m = 1.5;
  OccupancyMemory m(p);
  const std::vector<float> r{2.0f};
  m.insert(beams(r, 0.0, 1.0), 0.02, 0.05, 0.0, 0.35);
  EXPECT_NEAR(m.log_odds(m.cell_of(1.85, 0.05)), -0.405, 1e-6);
  EXPECT_EQ(m.log_odds(m.cell_of(1.95, 0.05)), 0.0);
  EXPECT_EQ(m.log_odds(m.cell_of(2.37, 0.05)), 0.0);
}

// The cells a scan turned occupied are listed until the next scan; a cell
// that was occupied already is not news.
TEST(NavOccupancy, NewlyOccupiedCellsAreListedPerScan) {
  OccupancyMemory m(tenth());
  const std::vector<float> r{1.0f};
  m.insert(beams(r, 0.0, 1.0), 0.02, 0.05, 0.0, 0.35);
  ASSERT_EQ(m.newly_occupied().size(), 1u);
  EXPECT_EQ(m.newly_occupied()[0], m.cell_of(1.37, 0.05));
  m.insert(beams(r, 0.0, 1.0), 0.02, 0.05, 0.0, 0.35);
  EXPECT_TRUE(m.newly_occupied().empty());
  EXPECT_FALSE(m.newly_occupied_overflow());
}

// Clamping at log(0.97/0.03) = 3.5 after 5 hits (5 * 0.847 = 4.24); then
// each miss takes 0.405: occupied until the 9th (3.5 - 9 * 0.405 < 0), and
// the floor is -2. The cell is (1.05, 1.05), on the 45 deg beam.
TEST(NavOccupancy, LogOddsClampAndDecay) {
  OccupancyMemory m(tenth());
  m.follow(0.0, 0.0);
  const Cell c = m.cell_of(1.05, 1.05);
  // Hits come from a beam ending at the cell; misses from one passing it.
  const std::vector<float> hit{static_cast<float>(std::hypot(1.05, 1.05) - 0.35)};
  const std::vector<float> pass{kInfF};
  for (int k = 0; k < 5; ++k) m.insert(beams(hit, kPi / 4, 1.0), 0.0, 0.0, 0.0, 0.35);
  EXPECT_NEAR(m.log_odds(c), 3.5, 1e-6);
  for (int k = 1; k <= 9; ++k) {
    m.insert(beams(pass, kPi / 4, 1.0), 0.0, 0.0, 0.0, 0.35);
    EXPECT_NEAR(m.log_odds(c), 3.5 - 0.405 * k, 1e-5);
    EXPECT_EQ(m.occupied(c), k < 9) << k;
  }
  for (int k = 0; k < 10; ++k) m.insert(beams(pass, kPi / 4, 1.0), 0.0, 0.0, 0.0, 0.35);
  EXPECT_NEAR(m.log_odds(c), -2.0, 1e-6);
}

// Two neighbouring returns of a 16-beam ring, beams 0 and 1 (22.5 deg
// apart), both 1.0 m clear: at (1.35, 0) and (1.247, 0.517), 2 * 1.35 *
// sin(11.25 deg) = 0.527 m apart. Joined (join 0.7): every row of cells
// between them (y 0.1 .. 0.5) has a hit at x 1.2 .. 1.4; with join 0.5 none.
TEST(NavOccupancy, NeighbouringReturnsCloserThanTheJoinAreJoined) {
  std::vector<float> r(16, kInfF);
  r[0] = 1.0f;
  r[1] = 1.0f;
  const auto row_blocked = [](const OccupancyMemory& m, double y) {
    return m.occupied(m.cell_of(1.25, y)) || m.occupied(m.cell_of(1.35, y));
  };
  OccupancyParams p = tenth();
  p.join_m = 0.7;
  OccupancyMemory joined(p);
  joined.insert(beams(r, 0.0, kPi / 8), 0.0, 0.0, 0.0, 0.35);
  OccupancyMemory apart(tenth());  // join 0: never
  apart.insert(beams(r, 0.0, kPi / 8), 0.0, 0.0, 0.0, 0.35);
  p.join_m = 0.5;
  OccupancyMemory too_far(p);
  too_far.insert(beams(r, 0.0, kPi / 8), 0.0, 0.0, 0.0, 0.35);
  for (const double y : {0.15, 0.25, 0.35}) {
    EXPECT_TRUE(row_blocked(joined, y)) << y;
    EXPECT_FALSE(row_blocked(apart, y)) << y;
    EXPECT_FALSE(row_blocked(too_far, y)) << y;
  }
}

// A 4 m window (40 cells) anchored at (0, 0) moves once the robot is more
// than 10 cells (a quarter) from its centre, keeping what it knew where it
// was in the world.
TEST(NavOccupancy, TheWindowRollsWithTheRobotAndKeepsWhatItKnew) {
  OccupancyMemory m(tenth());
  m.follow(0.0, 0.0);
  EXPECT_EQ(m.moves(), 1u);
  m.mark(m.cell_of(0.55, 0.25), true);
  m.follow(1.0, 0.0);  // 10 cells: stays
  EXPECT_EQ(m.moves(), 1u);
  m.follow(1.15, 0.0);  // 11 cells: moves, centred on the robot again
  EXPECT_EQ(m.moves(), 2u);
  EXPECT_EQ(m.cell_of(1.15, 0.0), (Cell{20, 20}));
  EXPECT_TRUE(m.occupied(m.cell_of(0.55, 0.25)));
  m.follow(-5.0, 0.0);  // the marked cell falls out, and what comes in is unknown
  EXPECT_FALSE(m.inside(m.cell_of(0.55, 0.25)));
  m.follow(0.0, 0.0);
  EXPECT_EQ(m.log_odds(m.cell_of(0.55, 0.25)), 0.0);
}

// ------------------------------------------------------ distance transform

// One occupied cell: 3 cells right 0.3 m, (3, 4) cells away 0.5 m; none: far.
TEST(NavOccupancy, ClearanceIsTheDistanceToTheNearestOccupiedCell) {
  OccupancyMemory m(tenth());
  m.follow(0.0, 0.0);
  m.update_clearance();
  EXPECT_EQ(m.clearance({5, 5}), OccupancyMemory::kFar);
  m.mark({10, 10}, true);
  m.update_clearance();
  EXPECT_FLOAT_EQ(m.clearance({10, 10}), 0.0f);
  EXPECT_FLOAT_EQ(m.clearance({13, 10}), 0.3f);
  EXPECT_FLOAT_EQ(m.clearance({13, 14}), 0.5f);
  EXPECT_FLOAT_EQ(m.clearance({0, 0}), static_cast<float>(0.1 * std::hypot(10, 10)));
}

// A return is placed where it fell in its cell: robot at (0.02, 0.05), beam
// 0 reading 1.0 m puts it at (1.37, 0.05), 0.7 cells into cell 13. The cell
// 3 to its right (centre x 1.65) is 0.28 m from it, not the centres' 0.3 m;
// the cell 4 above (centre (1.35, 0.45)) is hypot(0.02, 0.4) from it.
TEST(NavOccupancy, ClearanceIsMeasuredToWhereTheReturnFell) {
  OccupancyMemory m(tenth());
  const std::vector<float> r{1.0f};
  m.insert(beams(r, 0.0, 1.0), 0.02, 0.05, 0.0, 0.35);
  m.update_clearance();
  const Cell hit = m.cell_of(1.37, 0.05);
  EXPECT_NEAR(m.clearance({hit.i + 3, hit.j}), 0.28, 0.001);
  EXPECT_NEAR(m.clearance({hit.i, hit.j + 4}), std::hypot(0.02, 0.4), 0.001);
}

// Felzenszwalb's transform is exact: against brute force on random maps.
TEST(NavOccupancy, ClearanceMatchesBruteForceOnRandomMaps) {
  std::mt19937 rng(7);
  for (const double fill : {0.002, 0.02, 0.2}) {
    OccupancyMemory m(tenth(3.0));
    m.follow(0.0, 0.0);
    std::bernoulli_distribution occupied(fill);
    std::vector<Cell> marked;
    for (int j = 0; j < m.size(); ++j) {
      for (int i = 0; i < m.size(); ++i) {
        if (occupied(rng)) {
          m.mark({i, j}, true);
          marked.push_back({i, j});
        }
      }
    }
    ASSERT_FALSE(marked.empty());
    m.update_clearance();
    for (int j = 0; j < m.size(); ++j) {
      for (int i = 0; i < m.size(); ++i) {
        double best = std::numeric_limits<double>::infinity();
        for (const Cell& c : marked) best = std::min(best, std::hypot(c.i - i, c.j - j));
        ASSERT_NEAR(m.clearance({i, j}), 0.1 * best, 1e-5) << fill << " at " << i << "," << j;
      }
    }
  }
}

// ------------------------------------------------------------------ planner

// inscribed 0.37, inflation 0.4, weight 4: 1 + 4 x^2 with x = (0.77 - c) / 0.4.
TEST(NavGridPlanner, CostFactorHandComputed) {
  const PlanCosts k{0.37, 0.4, 4.0, 0.5};
  EXPECT_DOUBLE_EQ(GridPlanner::cost_factor(k, 0.37, 0.37), 5.0);
  EXPECT_NEAR(GridPlanner::cost_factor(k, 0.57, 0.37), 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(GridPlanner::cost_factor(k, 0.77, 0.37), 1.0);
  EXPECT_DOUBLE_EQ(GridPlanner::cost_factor(k, 3.0, 0.37), 1.0);
  EXPECT_LT(GridPlanner::cost_factor(k, 0.30, 0.37), 0.0);
  EXPECT_DOUBLE_EQ(GridPlanner::cost_factor(k, 0.30, 0.25), 9.0);  // near a tight start: crossable, dearest
  EXPECT_LT(GridPlanner::cost_factor(k, 0.20, 0.25), 0.0);         // but not tighter than the start
  EXPECT_LT(GridPlanner::cost_factor(k, 0.0, -1.0), 0.0);          // never through an occupied cell
}

// Empty map: 10 cells straight costs 1.0 m, 11 cells on the path; 10 cells
// diagonal costs 10 sqrt(2) * 0.1.
TEST(NavGridPlanner, EmptyMapPathsAreStraight) {
  OccupancyMemory m(tenth());
  m.follow(0.0, 0.0);
  m.update_clearance();
  GridPlanner g(m.size());
  const PlanCosts k;
  ASSERT_EQ(g.plan(m, k, 0.05, 0.05, 1.05, 0.05), PlanResult::kReached);
  EXPECT_EQ(g.path().size(), 11u);
  EXPECT_NEAR(g.cost(), 1.0, 1e-5);
  for (const Cell& c : g.path()) EXPECT_EQ(c.j, g.path().front().j);
  ASSERT_EQ(g.plan(m, k, 0.05, 0.05, 1.05, 1.05), PlanResult::kReached);
  EXPECT_NEAR(g.cost(), std::sqrt(2.0), 1e-5);
}

// An empty 16 m window of 5 cm cells, from (1, 1) towards (9, 3) — 160
// cells east, 40 north: every path of 120 straight and 40 diagonal moves in
// any order is shortest, so with ties left to the heap the search expanded
// the whole parallelogram between them (4,813 cells in the loop benchmark's
// scene). Ties broken towards the goal (kTieBreak, grid_planner.cpp): the
// way and little more. The cost stays the shortest.
TEST(NavGridPlanner, AnOpenFieldSearchExpandsTheWayNotTheField) {
  OccupancyParams p;
  p.resolution_m = 0.05;
  p.window_m = 16.0;
  OccupancyMemory m(p);
  m.follow(4.0, 2.0);
  m.update_clearance();
  GridPlanner g(m.size());
  const PlanCosts k;
  ASSERT_EQ(g.plan(m, k, 1.025, 1.025, 9.025, 3.025), PlanResult::kReached);
  EXPECT_NEAR(g.cost(), 0.05 * (120.0 + 40.0 * std::sqrt(2.0)), 1e-4);
  EXPECT_EQ(g.path().size(), 161U);
  EXPECT_LT(g.expanded(), 400U);
}

// A wall across x = 1 m with one gap 1.2 m wide (y 0.9 .. 2.1): the path
// from (0, 0) to (2, 0) goes through the gap's middle row band, keeping the
// inscribed radius from both sides.
TEST(NavGridPlanner, ThroughTheGapInAWall) {
  OccupancyMemory m(tenth(8.0));
  m.follow(0.0, 0.0);
  for (double y = -3.0; y <= 3.0; y += 0.1) {
    if (y > 0.85 && y < 2.15) continue;
    m.mark(m.cell_of(1.05, y), true);
  }
  m.update_clearance();
  GridPlanner g(m.size());
  const PlanCosts k{0.37, 0.4, 4.0, 0.5};
  ASSERT_EQ(g.plan(m, k, 0.05, 0.05, 2.05, 0.05), PlanResult::kReached);
  bool crossed = false;
  for (const Cell& c : g.path()) {
    EXPECT_GE(m.clearance(c), 0.37f - 1e-6f);
    if (c == m.cell_of(1.05, m.y_of(c.j))) {
      crossed = true;
      EXPECT_GT(m.y_of(c.j), 1.2);
      EXPECT_LT(m.y_of(c.j), 1.8);
    }
  }
  EXPECT_TRUE(crossed);
}

// Goal walled in (a ring of radius 0.5 m round it): no path to it; the path
// ends at the reachable cell nearest to it (kClosest), an inscribed radius
// (0.37 m) outside the ring, give or take a cell. Start boxed in by its 8
// neighbouring cells: nothing reachable (kNone).
TEST(NavGridPlanner, UnreachableGoalGivesThePathToTheNearestReachableCell) {
  OccupancyMemory m(tenth(8.0));
  m.follow(0.0, 0.0);
  for (int a = 0; a < 360; ++a) {
    const double t = a * kPi / 180.0;
    m.mark(m.cell_of(2.05 + 0.5 * std::cos(t), 0.05 + 0.5 * std::sin(t)), true);
  }
  m.update_clearance();
  GridPlanner g(m.size());
  const PlanCosts k{0.37, 0.4, 4.0, 0.5};
  ASSERT_EQ(g.plan(m, k, -1.0, 0.0, 2.05, 0.05), PlanResult::kClosest);
  const Cell end = g.path().back();
  const double off = std::hypot(m.x_of(end.i) - 2.05, m.y_of(end.j) - 0.05);
  EXPECT_GT(off, 0.5 + 0.37 - 0.15);
  EXPECT_LT(off, 0.5 + 0.37 + 0.15);
  const Cell start = m.cell_of(-1.0, 0.0);
  for (int di = -1; di <= 1; ++di) {
    for (int dj = -1; dj <= 1; ++dj) {
      if (di != 0 || dj != 0) m.mark({start.i + di, start.j + dj}, true);
    }
  }
  m.update_clearance();
  EXPECT_EQ(g.plan(m, k, -1.0, 0.0, 3.0, 0.0), PlanResult::kNone);
  EXPECT_TRUE(g.path().empty());
}

// The incremental distance transform is the whole window's, bit for bit:
// a robot wanders (random poses, random readings: returns, no returns, NaN,
// 16 or 64 beams), with cells forgotten and marked between scans, and a jump
// that moves the window; after 1-4 changes, the map brought up to date
// incrementally and a copy recomputed whole agree on every cell. Fails if a
// column, a row or a moved point is missed.
class NavOccupancyHorizon : public ::testing::TestWithParam<double> {};

TEST_P(NavOccupancyHorizon, IncrementalClearanceIsTheWholeTransform) {
  OccupancyParams p = tenth(8.0);
  p.join_m = 0.7;
  p.max_range_m = 2.5;
  p.max_clearance_m = GetParam();
  OccupancyMemory m(p);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-1.0, 1.0), turn(-kPi, kPi), range(0.0, 3.0), u(0.0, 1.0);
  std::size_t rows_checked = 0, incremental_runs = 0;
  for (int round = 0; round < 300; ++round) {
    const int changes = 1 + static_cast<int>(u(rng) * 4.0);
    for (int k = 0; k < changes; ++k) {
      const double x = round == 150 ? 3.5 : pos(rng), y = pos(rng);  // round 150: the window moves
      const std::size_t n = u(rng) < 0.5 ? 16 : 64;
      std::vector<float> r(n);
      for (float& v : r) {
        const double w = u(rng);
        v = w < 0.1 ? kInfF : w < 0.15 ? kNaNF : static_cast<float>(range(rng));
      }
      m.insert(beams(r, 0.0, 2.0 * kPi / static_cast<double>(n)), x, y, turn(rng), 0.35);
      const Cell c = m.cell_of(x + pos(rng), y + pos(rng));
      if (u(rng) < 0.3) m.forget(c);
      if (u(rng) < 0.2) m.mark(m.cell_of(x + pos(rng), y + pos(rng)), u(rng) < 0.5);
    }
    m.update_clearance();
    ++incremental_runs;
    OccupancyMemory whole = m;
    whole.invalidate_clearance();
    whole.update_clearance();
    const auto a = m.clearances(), b = whole.clearances();
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i], b[i]) << "round " << round << ", cell " << i % static_cast<std::size_t>(m.size())
                            << ", " << i / static_cast<std::size_t>(m.size());
    }
    rows_checked += static_cast<std::size_t>(m.size());
  }
  EXPECT_EQ(incremental_runs, 300U);
  EXPECT_GT(rows_checked, 0U);
}

INSTANTIATE_TEST_SUITE_P(Horizons, NavOccupancyHorizon, ::testing::Values(0.0, 0.5, 0.92));

// Below the horizon less a cell's diagonal, clearances are the unbounded
// transform's, bit for bit; above it, kFar or the same. The random map of
// the test above (horizon 0.5 m = 5 cells of 0.1 m).
TEST(NavOccupancy, AHorizonChangesNoClearanceBelowIt) {
  OccupancyParams p = tenth(8.0);
  p.join_m = 0.7;
  p.max_range_m = 2.5;
  OccupancyMemory unbounded(p);
  p.max_clearance_m = 0.5;
  OccupancyMemory bounded(p);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-1.0, 1.0), turn(-kPi, kPi), range(0.0, 3.0);
  std::size_t below = 0, cut = 0;
  for (int round = 0; round < 40; ++round) {
    std::vector<float> r(16);
    for (float& v : r) v = static_cast<float>(range(rng));
    const double x = pos(rng), y = pos(rng), a = turn(rng);
    unbounded.insert(beams(r, 0.0, kPi / 8), x, y, a, 0.35);
    bounded.insert(beams(r, 0.0, kPi / 8), x, y, a, 0.35);
    unbounded.update_clearance();
    bounded.update_clearance();
    const auto u = unbounded.clearances(), b = bounded.clearances();
    for (std::size_t i = 0; i < u.size(); ++i) {
      if (u[i] < 0.5F - 0.0708F) {
        ASSERT_EQ(b[i], u[i]) << i;
        ++below;
      } else if (b[i] == OccupancyMemory::kFar) {
        ++cut;
      } else {
        ASSERT_EQ(b[i], u[i]) << i;
      }
    }
  }
  EXPECT_GT(below, 1000U);
  EXPECT_GT(cut, 1000U);
}

// Nothing changed: no row is computed again, and the clearances stand.
TEST(NavOccupancy, AnUnchangedMapKeepsItsClearances) {
  OccupancyMemory m(tenth(8.0));
  m.mark(m.cell_of(0.5, 0.5), true);
  m.update_clearance();
  const Cell c = m.cell_of(1.5, 0.5);
  EXPECT_NEAR(m.clearance(c), 1.0, 1e-6);
  m.update_clearance();
  EXPECT_NEAR(m.clearance(c), 1.0, 1e-6);
  m.forget(m.cell_of(0.5, 0.5));
  m.update_clearance();
  EXPECT_EQ(m.clearance(c), OccupancyMemory::kFar);
}

// ------------------------------------------------------------ the behaviour

NavigatorParams plan_params() {
  NavigatorParams p = testing::test_params();
  p.escape.enabled = true;
  p.escape.behavior = "plan";
  p.escape.stall_s = 10.0;
  p.escape.plan.window_m = 12.0;
  p.escape.plan.resolution_m = 0.05;
  return p;
}

// A wall 0.5 m ahead of the ring of a robot at (x, 0) facing +x, seen by 5
// of 16 beams (0, +-22.5, +-45 deg).
std::vector<float> wall_ranges(double x_m) {
  std::vector<float> r(16, kInfF);
  for (int b : {0, 1, 2, 14, 15})
    r[static_cast<std::size_t>(b)] =
        static_cast<float>((0.85 - x_m) / std::cos(b < 8 ? b * kPi / 8 : (16 - b) * kPi / 8) - 0.35);
  return r;
}

// What the escape sees of it from the origin, heading for a goal at (5, 0).
Perception wall_perception(const ScanView& s, double speed_mps) {
  Perception per;
  per.scan = &s;
  per.speed_mps = speed_mps;
  per.max_speed_mps = 0.5;
  per.goal_x_m = 5.0;
  per.goal_distance_m = 5.0;
  return per;
}

// A wall 0.5 m ahead of a robot at the origin facing a goal at (5, 0),
// seen by 5 of 16 beams (0, +-22.5, +-45 deg): the plan goes round it, so
// the first motion turns away from straight ahead; not done (no closer to
// the goal), not failed. From (3, 0), past it with a clear line: done.
TEST(NavPlannedEscape, PlansRoundAWallAndLeavesPastIt) {
  NavigatorParams p = plan_params();
  p.escape.plan.background = true;
  const ControllerSet c = testing::seek_controllers();
  PlannedEscape e(BehaviorContext{p, c});
  const std::vector<float> r = wall_ranges(0.0);
  const ScanView s = beams(r, 0.0, kPi / 8);
  Perception per = wall_perception(s, 0.2);
  e.observe(per);
  e.activate(per);
  // The search runs in the background: this step brakes, blind to the way ...
  EXPECT_TRUE(e.searching());
  const Motion first = e.compute(per);
  EXPECT_EQ(first.delta_heading_rad, 0.0);
  EXPECT_DOUBLE_EQ(first.delta_speed_mps, -0.2);
  EXPECT_FALSE(e.done(per));
  // ... and the next takes it up (waited for: no live clock).
  e.observe(per);
  EXPECT_FALSE(e.searching());
  EXPECT_EQ(e.plans(), 1U);
  EXPECT_EQ(e.last_result(), PlanResult::kReached);
  EXPECT_TRUE(e.memory().occupied(e.memory().cell_of(0.85, 0.0)));
  const Motion m = e.compute(per);
  EXPECT_GT(std::abs(m.delta_heading_rad), 0.3);
  EXPECT_FALSE(e.done(per));
  EXPECT_FALSE(e.failed(per));
  ASSERT_FALSE(e.search().path.empty());
  for (const WorldCell& w : e.search().path) EXPECT_GE(e.clearance(e.memory().window(w)), 0.37f - 1e-6f);
  per.x_m = 3.0;
  per.goal_distance_m = 2.0;
  EXPECT_TRUE(e.done(per));
}

// The shipped choice, searches inside the step: the step that activates the
// escape has the path at once and turns away from the wall.
TEST(NavPlannedEscape, InTheStepThePathIsUsedAtOnce) {
  const NavigatorParams p = plan_params();
  ASSERT_FALSE(p.escape.plan.background);
  const ControllerSet c = testing::seek_controllers();
  PlannedEscape e(BehaviorContext{p, c});
  const std::vector<float> r = wall_ranges(0.0);
  const ScanView s = beams(r, 0.0, kPi / 8);
  const Perception per = wall_perception(s, 0.2);
  e.observe(per);
  e.activate(per);
  EXPECT_FALSE(e.searching());
  EXPECT_EQ(e.plans(), 1U);
  EXPECT_EQ(e.last_result(), PlanResult::kReached);
  EXPECT_GT(std::abs(e.compute(per).delta_heading_rad), 0.3);
}

// The background search is the search the step that asked for it would
// have run itself: the same path and the same clearances, on the map as of
// that step — though the map has taken more scans, and its window has
// moved, by the time the search is taken up. Scans come from five poses;
// the escape begins at the third; the robot then jumps 4 m (more than a
// quarter of the 12 m window), which moves the window.
TEST(NavPlannedEscape, ABackgroundSearchIsTheSearchOfTheStepThatAskedForIt) {
  NavigatorParams p = plan_params();
  p.escape.plan.background = true;
  const ControllerSet c = testing::seek_controllers();
  PlannedEscape background(BehaviorContext{p, c});
  p.escape.plan.background = false;
  PlannedEscape in_step(BehaviorContext{p, c});
  Perception per;
  per.max_speed_mps = 0.5;
  per.goal_x_m = 5.0;
  std::vector<std::vector<float>> ranges;
  for (double x : {-0.4, -0.2, 0.0, 0.0, 4.0}) ranges.push_back(wall_ranges(x));
  ranges.back().assign(16, kInfF);
  const double xs[] = {-0.4, -0.2, 0.0, 0.0, 4.0};
  for (std::size_t k = 0; k < 3; ++k) {
    const ScanView s = beams(ranges[k], 0.0, kPi / 8);
    per.scan = &s;
    per.x_m = xs[k];
    per.goal_distance_m = 5.0 - xs[k];
    background.observe(per);
    in_step.observe(per);
  }
  background.activate(per);
  in_step.activate(per);
  EXPECT_TRUE(background.searching());
  EXPECT_EQ(background.plans(), 0U);
  EXPECT_EQ(in_step.plans(), 1U);
  const EscapeSearch asked = in_step.search();
  const auto seen = in_step.memory().clearances();
  const std::vector<float> asked_clearance(seen.begin(), seen.end());
  ASSERT_EQ(asked.result, PlanResult::kReached);
  ASSERT_FALSE(asked.path.empty());
  for (std::size_t k = 3; k < 5; ++k) {
    const ScanView s = beams(ranges[k], 0.0, kPi / 8);
    per.scan = &s;
    per.x_m = xs[k];
    background.observe(per);
  }
  EXPECT_FALSE(background.searching());
  EXPECT_EQ(background.plans(), 1U);
  EXPECT_EQ(background.search().id, asked.id);
  EXPECT_EQ(background.search().result, asked.result);
  EXPECT_EQ(background.search().path, asked.path);
  EXPECT_EQ(background.search().moves, asked.moves);
  EXPECT_TRUE(background.search().clearance == asked_clearance);
  // The window has moved since: the search's clearances no longer apply
  // (kFar), the path's world cells still do.
  EXPECT_NE(background.memory().moves(), asked.moves);
  EXPECT_EQ(background.clearance(background.memory().cell_of(0.0, 0.0)), OccupancyMemory::kFar);
}

// Thousands of scans before a search (the queue of 1024 wraps round
// twice, the worker replays them in bursts): the search is still the one
// the step would have run. Random rings at random poses round the origin.
TEST(NavPlannedEscape, AQueueThatWrapsRoundLosesNoScan) {
  NavigatorParams p = plan_params();
  p.escape.plan.background = true;
  const ControllerSet c = testing::seek_controllers();
  PlannedEscape background(BehaviorContext{p, c});
  p.escape.plan.background = false;
  PlannedEscape in_step(BehaviorContext{p, c});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-1.5, 1.5), turn(-kPi, kPi), range(0.1, 2.5), u(0.0, 1.0);
  Perception per;
  per.max_speed_mps = 0.5;
  per.goal_x_m = 5.0;
  std::vector<float> r(16);
  const ScanView s = beams(r, 0.0, kPi / 8);  // a view of r, alive as long as per uses it
  per.scan = &s;
  for (int k = 0; k < 2500; ++k) {
    for (float& v : r) v = u(rng) < 0.3 ? static_cast<float>(range(rng)) : kInfF;
    per.x_m = pos(rng);
    per.y_m = pos(rng);
    per.heading_rad = turn(rng);
    per.goal_distance_m = std::hypot(5.0 - per.x_m, per.y_m);
    background.observe(per);
    in_step.observe(per);
  }
  background.activate(per);
  in_step.activate(per);
  background.observe(per);
  ASSERT_EQ(background.plans(), 1U);
  EXPECT_EQ(background.search().result, in_step.search().result);
  EXPECT_EQ(background.search().path, in_step.search().path);
  const auto seen = in_step.memory().clearances();
  EXPECT_TRUE(background.search().clearance == std::vector<float>(seen.begin(), seen.end()));
}

// Under a live clock the step never waits for the search: it brakes until a
// later step finds the search done and takes it up.
TEST(NavPlannedEscape, UnderALiveClockTheSearchIsTakenUpOnceReady) {
  NavigatorParams p = plan_params();
  p.escape.plan.background = true;
  const ControllerSet c = testing::seek_controllers();
  PlannedEscape e(BehaviorContext{p, c});
  const std::vector<float> r = wall_ranges(0.0);
  const ScanView s = beams(r, 0.0, kPi / 8);
  Perception per = wall_perception(s, 0.1);
  per.realtime = true;
  e.observe(per);
  e.activate(per);
  int steps = 0;
  while (e.searching() && steps < 2000) {
    EXPECT_DOUBLE_EQ(e.compute(per).delta_speed_mps, -0.1);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    e.observe(per);
    ++steps;
  }
  ASSERT_FALSE(e.searching()) << "not taken up in 10 s";
  EXPECT_EQ(e.last_result(), PlanResult::kReached);
  EXPECT_GT(std::abs(e.compute(per).delta_heading_rad), 0.3);
}

// Registered under "plan"; the navigator runs it and reports escaping.
TEST(NavPlannedEscape, TheNavigatorRunsItWhenStuck) {
  NavigatorParams p = plan_params();
  p.stuck = {5.0, 0.25, 0.0, 0.02};
  Navigator nav(p, testing::seek_controllers());
  std::vector<float> r(16, kInfF);
  const ScanView s = beams(r, 0.0, kPi / 8);
  Goal g;
  g.id = 1;
  g.x_m = 10.0;
  nav.set_goal(g);
  StepInput in;
  in.scan = s;
  in.time_s = 0.0;
  EXPECT_EQ(nav.step(in).state, NavState::kMoving);
  in.time_s = 5.0;
  EXPECT_EQ(nav.step(in).state, NavState::kEscaping);
  EXPECT_EQ(nav.active_behavior(), "plan");
}

}  // namespace
}  // namespace fzm::navigator
