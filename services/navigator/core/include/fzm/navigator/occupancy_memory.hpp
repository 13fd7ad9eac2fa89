#pragma once
/// @file
/// A short-term map of what the range ring has seen: a square window of
/// log-odds occupancy cells that rolls with the robot (Nav2's rolling local
/// costmap), updated each step by the ring's beams (hit: the cell of the
/// return; miss: the cells the beam crossed), and the distance from every
/// cell to the nearest occupied one (an exact Euclidean distance transform,
/// Felzenszwalb & Huttenlocher's, kept up to date incrementally: only the
/// columns and rows a change can reach are computed again).
///
/// Why not OctoMap: the planner reads every cell of the window per search,
/// which a dense array does in O(1) and an octree in O(depth); the map is
/// 2-D; and the navigator's step must not allocate, which a fixed window
/// guarantees. The sensor model is OctoMap's default (hit 0.7, miss 0.4,
/// clamped to [0.12, 0.97]), so an obstacle seen twice survives several
/// grazing misses and a cell a moving obstacle left is cleared again.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "fzm/navigator/scan.hpp"

namespace fzm::navigator {

struct OccupancyParams {
  double resolution_m = 0.05;     ///< cell edge
  double window_m = 16.0;         ///< edge of the square window around the robot
  double hit_log_odds = 0.847;    ///< log(0.7 / 0.3)
  double miss_log_odds = -0.405;  ///< log(0.4 / 0.6)
  double min_log_odds = -2.0;     ///< clamping, log(0.12 / 0.88)
  double max_log_odds = 3.5;      ///< log(0.97 / 0.03)
  /// Returns of neighbouring beams closer together than this are joined by
  /// a segment of hits (0: never). With the robot's diameter it is exact: a
  /// disc cannot pass between two points closer than its diameter, and a
  /// sparse ring (16 beams, 22.5 deg) otherwise leaves a box's corner unseen
  /// between two beams.
  double join_m = 0.0;
  /// Returns beyond this are not marked and beams are traced no further
  /// (OctoMap's maxrange): far returns say little about where the robot can
  /// go next, and the cost of a scan grows with the traced length.
  double max_range_m = 3.0;
  /// Clearances beyond this are not computed: clearance() gives kFar for a
  /// cell whose nearest occupied cell (centre to centre) is farther (0: no
  /// bound). A consumer that compares clearances only with thresholds below
  /// this less a cell's diagonal sees no difference; what it buys is that a
  /// change reaches only the cells within this of it, which is what keeps
  /// the incremental update small.
  double max_clearance_m = 0.0;
};

/// Integer cell coordinates inside the window.
struct Cell {
  int i = 0, j = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

/// A cell by its world index (floor(x / resolution), floor(y / resolution)):
/// what stays the same when the window moves.
struct WorldCell {
  long i = 0, j = 0;
  friend bool operator==(const WorldCell&, const WorldCell&) = default;
};

class OccupancyMemory {
 public:
  /// Throws std::invalid_argument for a resolution or window that is not
  /// positive and finite, or a window of fewer than 8 cells.
  explicit OccupancyMemory(const OccupancyParams& params);

  /// Forgets everything (cells unknown, window unanchored).
  void clear() noexcept;

  /// Keeps the window around (x, y): the first call centres it there; later
  /// calls move it by whole cells (the contents kept, cells that leave are
  /// forgotten) when (x, y) is more than a quarter of the window from its
  /// centre.
  void follow(double x_m, double y_m) noexcept;

  /// One ring scan taken at pose (x, y, heading) by sensors on a ring of
  /// `ring_radius_m` around the centre (readings are clearances from the
  /// ring, scan.hpp). A finite reading marks its return's cell a hit and
  /// the cells before it misses; +inf marks misses out to range_max_m; NaN
  /// is skipped. Beams are clipped at the window's edge. All misses are
  /// applied before the hits (and the joins, params.join_m), so that one
  /// beam of a scan does not clear another's return.
  void insert(const ScanView& scan, double x_m, double y_m, double heading_rad,
              double ring_radius_m) noexcept;

  /// Cells that became occupied during the last insert() (up to
  /// kNewlyOccupied of them; newly_occupied_overflow() says when more did):
  /// what a follower of an existing path must check it against.
  std::span<const Cell> newly_occupied() const noexcept { return {newly_.data(), newly_count_}; }
  bool newly_occupied_overflow() const noexcept { return newly_overflow_; }
  static constexpr std::size_t kNewlyOccupied = 64;

  /// Marks one cell (for tests and for bodies known a priori).
  void mark(Cell c, bool occupied) noexcept;

  /// Makes one cell unknown (log-odds 0: free, and a single hit occupies it
  /// again): what a moving obstacle left (tracking.clear_*), so that a
  /// static return wrongly forgotten comes back with the next scan.
  void forget(Cell c) noexcept;

  /// Brings clearance() up to date: the whole window after the window moved
  /// (O(cells)), else only the columns and rows the changes since the last
  /// call can reach — the same values, bit for bit.
  void update_clearance() noexcept;
  /// Makes the next update_clearance() recompute the whole window (for
  /// benchmarks and tests that compare the two).
  void invalidate_clearance() noexcept { whole_dirty_ = true; }

  int size() const noexcept { return n_; }
  double resolution_m() const noexcept { return res_; }
  bool anchored() const noexcept { return anchored_; }
  /// How often the window has moved (cells of an earlier window are stale
  /// when this changed).
  std::uint64_t moves() const noexcept { return moves_; }
  bool inside(Cell c) const noexcept { return c.i >= 0 && c.j >= 0 && c.i < n_ && c.j < n_; }
  /// The window cell that holds (x, y); may be outside the window.
  Cell cell_of(double x_m, double y_m) const noexcept;
  WorldCell world(Cell c) const noexcept { return {origin_i_ + c.i, origin_j_ + c.j}; }
  Cell window(WorldCell w) const noexcept {
    return {static_cast<int>(w.i - origin_i_), static_cast<int>(w.j - origin_j_)};
  }
  /// Centre of a world cell.
  double x_of(WorldCell w) const noexcept { return (static_cast<double>(w.i) + 0.5) * res_; }
  double y_of(WorldCell w) const noexcept { return (static_cast<double>(w.j) + 0.5) * res_; }
  /// Centre of a window cell, world frame.
  double x_of(int i) const noexcept { return (static_cast<double>(origin_i_ + i) + 0.5) * res_; }
  double y_of(int j) const noexcept { return (static_cast<double>(origin_j_ + j) + 0.5) * res_; }

  double log_odds(Cell c) const noexcept { return log_odds_[index(c)]; }
  /// log-odds > 0: more likely occupied than not; unknown cells (0) are free.
  bool occupied(Cell c) const noexcept { return log_odds_[index(c)] > 0.0F; }
  /// Distance (m) from the cell's centre to the return recorded in the
  /// nearest occupied cell (where in that cell the last return fell, to
  /// 1/256 of a cell; its centre for cells marked or joined) as of the last
  /// update_clearance(); kFar when there is none. Cell centres alone would
  /// be up to half a diagonal (3.5 cm at 5 cm cells) off — as much as the
  /// margin the robot keeps in a gap it barely fits through.
  float clearance(Cell c) const noexcept { return clearance_[index(c)]; }
  static constexpr float kFar = 1.0e9F;
  /// All clearances, window order (size() * size() of them).
  std::span<const float> clearances() const noexcept { return clearance_; }

 private:
  std::size_t index(Cell c) const noexcept {
    return static_cast<std::size_t>(c.j) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(c.i);
  }
  void update(Cell c, float delta) noexcept;
  void record_point(Cell c, double x_m, double y_m) noexcept;
  void set_point(Cell c, std::uint16_t point) noexcept;
  void column_pass(std::size_t i) noexcept;
  /// The second pass for the cells [from, to] of row j: the lower envelope
  /// over the columns that can be their nearest within the horizon.
  void row_pass(std::size_t j, int from, int to) noexcept;
  void row_points(std::size_t j, int from, int to) noexcept;
  /// Bresenham from `from` to `to`, clipped at the window: `on_way` for the
  /// cells before `to`, `at_end` for `to`.
  void trace(Cell from, Cell to, float on_way, float at_end) noexcept;
  void transform_1d(std::size_t count) noexcept;  // squared EDT of f_[0..count) into d_

  OccupancyParams params_;
  double res_;
  int n_;
  bool anchored_ = false;
  std::uint64_t moves_ = 0;
  std::array<Cell, kNewlyOccupied> newly_{};
  std::size_t newly_count_ = 0;
  bool newly_overflow_ = false;
  long origin_i_ = 0, origin_j_ = 0;                   // world cell index of window cell (0, 0)
  std::vector<float> log_odds_, scratch_, clearance_;  // scratch_: follow()'s shifted copy
  // Where in each cell its last return fell: x and y in 1/256 of a cell.
  std::vector<std::uint16_t> point_, point_scratch_;
  // Distance transform, first pass: rows to the nearest occupied cell of the
  // column, and its row.
  std::vector<float> first_rows_;
  std::vector<std::uint32_t> nearest_row_;
  // ... and the column of the nearest occupied cell (kNoColumn: none).
  static constexpr std::uint16_t kNoColumn = 0xFFFF;
  std::vector<std::uint16_t> nearest_column_;
  // What changed since the last update_clearance(): columns with a cell
  // that turned occupied or free, occupied cells whose point moved, or
  // everything (the window moved).
  static constexpr std::size_t kMovedPoints = 4096;
  bool whole_dirty_ = true;
  std::vector<std::uint8_t> column_dirty_;
  // Per row, the columns whose first-pass entry changed, and the columns a
  // moved point may be the nearest of ([lo, hi]; lo > hi: none).
  std::vector<int> changed_lo_, changed_hi_, points_lo_, points_hi_;
  int horizon_ = 0;        // max_clearance_m in cells (the window when unbounded)
  double horizon2_ = 0.0;  // its square (unbounded: +inf)
  std::vector<Cell> moved_;
  std::vector<float> column_rows_;  // one column's first pass
  std::vector<std::uint32_t> column_nearest_;
  // Distance-transform scratch (Felzenszwalb & Huttenlocher's lower envelope).
  std::vector<double> f_, d_, z_;
  std::vector<std::size_t> v_, arg_;
};

}  // namespace fzm::navigator
