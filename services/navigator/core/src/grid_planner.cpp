#include "fzm/navigator/grid_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace fzm::navigator {

namespace {
// The heuristic weighs 0.1 % more than the way behind (keys g + 1.001 h):
// of cells whose f = g + h tie, the one nearer the goal comes out first.
// On an open 8-connected grid every order of the straight and diagonal
// moves is shortest, and with ties left to the heap A* expanded the whole
// parallelogram between start and goal (4,813 cells for a path of 160 in
// fzm-bench-navigator-loop's scene: 0.5 ms). A path found is at most 0.1 %
// longer than the shortest (weighted A*), and of equal-cost paths a
// different one may be chosen.
constexpr double kTieBreak = 1.001;
}  // namespace

GridPlanner::GridPlanner(int size_cells) : n_(size_cells) {
  if (size_cells <= 0) throw std::invalid_argument("grid planner: the window must have cells");
  const auto total = static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_);
  seen_.assign(total, 0);
  closed_.assign(total, 0);
  g_.assign(total, 0.0F);
  key_.assign(total, 0.0F);
  parent_.assign(total, -1);
  heap_pos_.assign(total, -1);
  heap_.assign(total, 0);
  path_.reserve(total);
}

double GridPlanner::cost_factor(const PlanCosts& costs, double clearance_m, double floor_m) noexcept {
  if (clearance_m <= 0.0 || clearance_m < floor_m) return -1.0;
  if (clearance_m < costs.inscribed_m) return 1.0 + 2.0 * costs.cost_weight;
  if (costs.inflation_m <= 0.0 || clearance_m >= costs.inscribed_m + costs.inflation_m) return 1.0;
  const double x =
      (costs.inscribed_m + costs.inflation_m - clearance_m) / costs.inflation_m;  // 1 at inscribed
  return 1.0 + costs.cost_weight * x * x;
}

void GridPlanner::sift_up(std::size_t at) noexcept {
  const std::uint32_t c = heap_[at];
  while (at > 0) {
    const std::size_t up = (at - 1) / 2;
    if (!(key_[c] < key_[heap_[up]])) break;
    heap_[at] = heap_[up];
    heap_pos_[heap_[at]] = static_cast<std::int32_t>(at);
    at = up;
  }
  heap_[at] = c;
  heap_pos_[c] = static_cast<std::int32_t>(at);
}

void GridPlanner::sift_down(std::size_t at) noexcept {
  const std::uint32_t c = heap_[at];
  while (true) {
    std::size_t child = 2 * at + 1;
    if (child >= heap_size_) break;
    if (child + 1 < heap_size_ && key_[heap_[child + 1]] < key_[heap_[child]]) ++child;
    if (!(key_[heap_[child]] < key_[c])) break;
    heap_[at] = heap_[child];
    heap_pos_[heap_[at]] = static_cast<std::int32_t>(at);
    at = child;
  }
  heap_[at] = c;
  heap_pos_[c] = static_cast<std::int32_t>(at);
}

void GridPlanner::push(std::uint32_t cell, float key) noexcept {
  key_[cell] = key;
  if (heap_pos_[cell] >= 0) {  // decrease-key
    sift_up(static_cast<std::size_t>(heap_pos_[cell]));
    return;
  }
  heap_[heap_size_] = cell;
  heap_pos_[cell] = static_cast<std::int32_t>(heap_size_);
  ++heap_size_;
  sift_up(heap_size_ - 1);
}

std::uint32_t GridPlanner::pop() noexcept {
  const std::uint32_t top = heap_[0];
  heap_pos_[top] = -1;
  --heap_size_;
  if (heap_size_ > 0) {
    heap_[0] = heap_[heap_size_];
    heap_pos_[heap_[0]] = 0;
    sift_down(0);
  }
  return top;
}

PlanResult GridPlanner::plan(const OccupancyMemory& map, const PlanCosts& costs, double sx, double sy,
                             double gx, double gy) noexcept {
  path_.clear();
  cost_ = 0.0;
  expanded_ = 0;
  if (map.size() != n_) return PlanResult::kNone;
  const Cell start = map.cell_of(sx, sy);
  if (!map.inside(start)) return PlanResult::kNone;
  Cell goal = map.cell_of(gx, gy);
  const bool goal_inside = map.inside(goal);
  goal.i = std::clamp(goal.i, 0, n_ - 1);
  goal.j = std::clamp(goal.j, 0, n_ - 1);

  // Stale stamps from 2^32 searches ago would read as current: start over.
  if (++search_ == 0) {
    std::fill(seen_.begin(), seen_.end(), 0);
    std::fill(closed_.begin(), closed_.end(), 0);
    search_ = 1;
  }
  for (std::size_t k = 0; k < heap_size_; ++k) heap_pos_[heap_[k]] = -1;
  heap_size_ = 0;

  const double res = map.resolution_m();
  const auto id = [this](Cell c) {
    return static_cast<std::uint32_t>(c.j) * static_cast<std::uint32_t>(n_) + static_cast<std::uint32_t>(c.i);
  };
  const auto cell = [this](std::uint32_t k) {
    return Cell{static_cast<int>(k % static_cast<std::uint32_t>(n_)),
                static_cast<int>(k / static_cast<std::uint32_t>(n_))};
  };
  // Octile distance: exact for 8-connected moves on free cells, and a lower
  // bound of any path's cost since every factor is >= 1.
  const auto h = [&](Cell c) {
    const double di = std::abs(c.i - goal.i), dj = std::abs(c.j - goal.j);
    return res * (std::max(di, dj) + (std::numbers::sqrt2 - 1.0) * std::min(di, dj));
  };
  const double relax2 = costs.start_relax_m * costs.start_relax_m;
  const double start_floor =
      std::min(costs.inscribed_m, static_cast<double>(map.clearance(start)) - 0.5 * res);
  const auto factor = [&](Cell c) {
    const double dx = (c.i - start.i) * res, dy = (c.j - start.j) * res;
    const double floor = dx * dx + dy * dy <= relax2 ? start_floor : costs.inscribed_m;
    return cost_factor(costs, static_cast<double>(map.clearance(c)), floor);
  };
  const std::uint32_t s = id(start), gk = id(goal);
  seen_[s] = search_;
  g_[s] = 0.0F;
  parent_[s] = -1;
  push(s, static_cast<float>(kTieBreak * h(start)));
  std::uint32_t best = s;
  double best_h = h(start);
  bool reached = false;
  constexpr int kDi[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  constexpr int kDj[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (heap_size_ > 0) {
    const std::uint32_t k = pop();
    closed_[k] = search_;
    ++expanded_;
    const Cell c = cell(k);
    const double hc = h(c);
    if (hc < best_h) {
      best_h = hc;
      best = k;
    }
    if (k == gk) {
      reached = true;
      break;
    }
    const double fc = factor(c);
    for (int m = 0; m < 8; ++m) {
      const Cell nb{c.i + kDi[m], c.j + kDj[m]};
      if (!map.inside(nb)) continue;
      const std::uint32_t nk = id(nb);
      if (closed_[nk] == search_ || map.occupied(nb)) continue;
      const double fn = factor(nb);
      if (fn < 0.0) continue;
      const bool diagonal = m >= 4;
      if (diagonal && (map.occupied({c.i + kDi[m], c.j}) || map.occupied({c.i, c.j + kDj[m]}))) continue;
      const double step = res * (diagonal ? std::numbers::sqrt2 : 1.0) * 0.5 * (std::max(fc, 1.0) + fn);
      const double g = static_cast<double>(g_[k]) + step;
      if (seen_[nk] == search_ && !(g < static_cast<double>(g_[nk]))) continue;
      seen_[nk] = search_;
      g_[nk] = static_cast<float>(g);
      parent_[nk] = static_cast<std::int32_t>(k);
      push(nk, static_cast<float>(g + kTieBreak * h(nb)));
    }
  }
  const std::uint32_t end = reached ? gk : best;
  if (end == s) return reached ? PlanResult::kReached : PlanResult::kNone;
  for (std::int32_t k = static_cast<std::int32_t>(end); k >= 0; k = parent_[static_cast<std::uint32_t>(k)]) {
    path_.push_back(cell(static_cast<std::uint32_t>(k)));
  }
  std::reverse(path_.begin(), path_.end());
  cost_ = static_cast<double>(g_[end]);
  return reached && goal_inside ? PlanResult::kReached : PlanResult::kClosest;
}

}  // namespace fzm::navigator
