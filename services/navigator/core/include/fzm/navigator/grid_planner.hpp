#pragma once
/// @file
/// A* over an OccupancyMemory window: 8-connected, with the costs of Nav2's
/// inflation layer in a simpler form — a cell whose clearance is below the
/// inscribed radius cannot hold the robot, and between that and
/// inscribed + inflation a cell costs more the closer it is, so paths keep
/// away from obstacles where there is room and still use gaps the robot
/// fits through. Unknown cells are free (the free-space assumption of
/// planning in unknown terrain: the plan is revised as the ring sees more).
/// All memory is allocated by the constructor; plan() does not allocate.

#include <cstdint>
#include <vector>

#include "fzm/navigator/occupancy_memory.hpp"

namespace fzm::navigator {

struct PlanCosts {
  double inscribed_m = 0.37;  ///< clearance below which a cell is not traversable
  double inflation_m = 0.4;   ///< extra cost from inscribed_m out to inscribed_m + this
  double cost_weight = 4.0;   ///< step cost factor 1 + weight at inscribed_m, falling quadratically to 1
  /// Within this of the start, cells below inscribed_m may be crossed, at
  /// the highest cost, if they are no tighter than the start (half a cell
  /// allowed): the robot may already be closer to an obstacle than the
  /// inscribed radius and must be able to leave — but not to squeeze on.
  double start_relax_m = 0.5;
};

enum class PlanResult {
  kReached,  ///< a path to the goal's cell
  kClosest,  ///< no path to the goal (or it is outside the window): a path to the reachable cell nearest to
             ///< it
  kNone,     ///< nothing reachable beyond the start
};

class GridPlanner {
 public:
  /// For windows of `size_cells` x `size_cells` (OccupancyMemory::size()).
  explicit GridPlanner(int size_cells);

  /// Plans from (sx, sy) to (gx, gy) on `map` (its clearance() must be up
  /// to date). The path (cell centres, start first) is path().
  PlanResult plan(const OccupancyMemory& map, const PlanCosts& costs, double sx, double sy, double gx,
                  double gy) noexcept;

  const std::vector<Cell>& path() const noexcept { return path_; }
  /// Cost of path() (metres weighted by the inflation factors).
  double cost() const noexcept { return cost_; }
  /// Cells expanded by the last plan() (for benchmarks and tests).
  std::size_t expanded() const noexcept { return expanded_; }

  /// The step cost factor of a cell of clearance `clearance_m`; < 0 when the
  /// robot cannot stand there: below `floor_m` (inscribed_m, or less near the
  /// start), or on an occupied cell.
  static double cost_factor(const PlanCosts& costs, double clearance_m, double floor_m) noexcept;

 private:
  void push(std::uint32_t cell, float key) noexcept;
  std::uint32_t pop() noexcept;
  void sift_up(std::size_t at) noexcept;
  void sift_down(std::size_t at) noexcept;

  int n_;
  std::uint32_t search_ = 0;           // stamp of the current search
  std::vector<std::uint32_t> seen_;    // == search_: g_ and parent_ are valid
  std::vector<std::uint32_t> closed_;  // == search_: expanded
  std::vector<float> g_, key_;
  std::vector<std::int32_t> parent_;
  std::vector<std::int32_t> heap_pos_;  // index in heap_, -1: not in it
  std::vector<std::uint32_t> heap_;
  std::size_t heap_size_ = 0;
  std::vector<Cell> path_;
  double cost_ = 0.0;
  std::size_t expanded_ = 0;
};

}  // namespace fzm::navigator
