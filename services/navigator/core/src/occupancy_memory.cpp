#include "fzm/navigator/occupancy_memory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace fzm::navigator {

namespace {
// Squared cells standing for "no occupied cell on this line": far above any
// real squared distance in a 4096-cell window (2 * 4096^2 = 3.4e7), small
// enough that adding q^2 to it stays exact in a double.
constexpr double kUnreached = 1.0e12;
constexpr std::uint16_t kCentre = 0x8080;  // (128, 128) / 256: the centre
constexpr float kUnreachedRows = 1.0e6F;   // first pass: no occupied cell in the column
}  // namespace

OccupancyMemory::OccupancyMemory(const OccupancyParams& params) : params_(params), res_(params.resolution_m) {
  if (!(std::isfinite(res_) && res_ > 0.0) || !(std::isfinite(params.window_m) && params.window_m > 0.0)) {
    throw std::invalid_argument("occupancy memory: resolution and window must be positive");
  }
  const double cells = std::ceil(params.window_m / res_);
  if (cells < 8.0 || cells > 4096.0) {
    throw std::invalid_argument("occupancy memory: the window must be 8 to 4096 cells wide");
  }
  n_ = static_cast<int>(cells);
  const auto total = static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_);
  log_odds_.assign(total, 0.0F);
  scratch_.assign(total, 0.0F);
  clearance_.assign(total, kFar);
  f_.assign(static_cast<std::size_t>(n_), 0.0);
  d_.assign(static_cast<std::size_t>(n_), 0.0);
  z_.assign(static_cast<std::size_t>(n_) + 1, 0.0);
  v_.assign(static_cast<std::size_t>(n_), 0);
  arg_.assign(static_cast<std::size_t>(n_), 0);
  point_.assign(total, kCentre);
  point_scratch_.assign(total, kCentre);
  nearest_row_.assign(total, 0);
  first_rows_.assign(total, kUnreachedRows);
  nearest_column_.assign(total, kNoColumn);
  column_dirty_.assign(static_cast<std::size_t>(n_), 0);
  changed_lo_.assign(static_cast<std::size_t>(n_), n_);
  changed_hi_.assign(static_cast<std::size_t>(n_), -1);
  points_lo_.assign(static_cast<std::size_t>(n_), n_);
  points_hi_.assign(static_cast<std::size_t>(n_), -1);
  if (params.max_clearance_m > 0.0 && std::isfinite(params.max_clearance_m)) {
    horizon_ = static_cast<int>(std::min(std::ceil(params.max_clearance_m / res_), static_cast<double>(n_)));
    horizon2_ = static_cast<double>(horizon_) * static_cast<double>(horizon_);
  } else {
    horizon_ = n_;
    horizon2_ = std::numeric_limits<double>::infinity();
  }
  column_rows_.assign(static_cast<std::size_t>(n_), 0.0F);
  column_nearest_.assign(static_cast<std::size_t>(n_), 0);
  moved_.reserve(kMovedPoints);
}

void OccupancyMemory::clear() noexcept {
  std::fill(log_odds_.begin(), log_odds_.end(), 0.0F);
  std::fill(clearance_.begin(), clearance_.end(), kFar);
  anchored_ = false;
  whole_dirty_ = true;
}

void OccupancyMemory::forget(Cell c) noexcept {
  if (!inside(c)) return;
  float& l = log_odds_[index(c)];
  if (l > 0.0F) column_dirty_[static_cast<std::size_t>(c.i)] = 1;
  l = 0.0F;
}

Cell OccupancyMemory::cell_of(double x_m, double y_m) const noexcept {
  const auto wi = static_cast<long>(std::floor(x_m / res_));
  const auto wj = static_cast<long>(std::floor(y_m / res_));
  return {static_cast<int>(wi - origin_i_), static_cast<int>(wj - origin_j_)};
}

void OccupancyMemory::follow(double x_m, double y_m) noexcept {
  if (!std::isfinite(x_m) || !std::isfinite(y_m)) return;
  const auto wi = static_cast<long>(std::floor(x_m / res_));
  const auto wj = static_cast<long>(std::floor(y_m / res_));
  const long half = n_ / 2;
  if (!anchored_) {
    origin_i_ = wi - half;
    origin_j_ = wj - half;
    anchored_ = true;
    ++moves_;
    return;
  }
  const long quarter = n_ / 4;
  if (std::labs(wi - (origin_i_ + half)) <= quarter && std::labs(wj - (origin_j_ + half)) <= quarter) return;
  const long di = (wi - half) - origin_i_, dj = (wj - half) - origin_j_;
  for (int j = 0; j < n_; ++j) {
    for (int i = 0; i < n_; ++i) {
      const long si = i + di, sj = j + dj;
      const bool kept = si >= 0 && sj >= 0 && si < n_ && sj < n_;
      const std::size_t from = kept ? index({static_cast<int>(si), static_cast<int>(sj)}) : 0;
      scratch_[index({i, j})] = kept ? log_odds_[from] : 0.0F;
      point_scratch_[index({i, j})] = kept ? point_[from] : kCentre;
    }
  }
  log_odds_.swap(scratch_);
  point_.swap(point_scratch_);
  origin_i_ += di;
  origin_j_ += dj;
  ++moves_;
  std::fill(clearance_.begin(), clearance_.end(), kFar);  // stale until the next update_clearance()
  whole_dirty_ = true;
}

void OccupancyMemory::update(Cell c, float delta) noexcept {
  float& l = log_odds_[index(c)];
  const bool was = l > 0.0F;
  l = std::clamp(l + delta, static_cast<float>(params_.min_log_odds),
                 static_cast<float>(params_.max_log_odds));
  if (was != (l > 0.0F)) column_dirty_[static_cast<std::size_t>(c.i)] = 1;
  if (!was && l > 0.0F) {
    if (newly_count_ < newly_.size()) {
      newly_[newly_count_++] = c;
    } else {
      newly_overflow_ = true;
    }
  }
}

void OccupancyMemory::record_point(Cell c, double x_m, double y_m) noexcept {
  const auto sub = [this](double v, long origin, int cell) {
    const double u = (v / res_ - static_cast<double>(origin + cell)) * 256.0;
    return static_cast<std::uint16_t>(std::clamp(std::round(u), 0.0, 255.0));
  };
  set_point(c, static_cast<std::uint16_t>(sub(x_m, origin_i_, c.i) << 8 | sub(y_m, origin_j_, c.j)));
}

void OccupancyMemory::set_point(Cell c, std::uint16_t point) noexcept {
  std::uint16_t& p = point_[index(c)];
  if (p == point) return;
  p = point;
  // Only an occupied cell's point is ever read (a free one's is read again
  // once it turns occupied, which dirties its column anyway).
  if (log_odds_[index(c)] <= 0.0F) return;
  if (moved_.size() < kMovedPoints) {
    moved_.push_back(c);
  } else {
    whole_dirty_ = true;
  }
}

void OccupancyMemory::mark(Cell c, bool occupied) noexcept {
  if (!inside(c)) return;
  float& l = log_odds_[index(c)];
  if ((l > 0.0F) != occupied) column_dirty_[static_cast<std::size_t>(c.i)] = 1;
  l = static_cast<float>(occupied ? params_.max_log_odds : params_.min_log_odds);
  set_point(c, kCentre);
}

void OccupancyMemory::trace(Cell from, Cell to, float on_way, float at_end) noexcept {
  int i = from.i, j = from.j;
  const int di = std::abs(to.i - i), dj = -std::abs(to.j - j);
  const int si = i < to.i ? 1 : -1, sj = j < to.j ? 1 : -1;
  int err = di + dj;
  while (inside({i, j})) {
    if (i == to.i && j == to.j) {
      if (at_end != 0.0F) update({i, j}, at_end);
      return;
    }
    if (on_way != 0.0F) update({i, j}, on_way);
    const int e2 = 2 * err;
    if (e2 >= dj) {
      err += dj;
      i += si;
    }
    if (e2 <= di) {
      err += di;
      j += sj;
    }
  }
}

void OccupancyMemory::insert(const ScanView& scan, double x_m, double y_m, double heading_rad,
                             double ring_radius_m) noexcept {
  if (!anchored_) follow(x_m, y_m);
  newly_count_ = 0;
  newly_overflow_ = false;
  const auto hit = static_cast<float>(params_.hit_log_odds);
  const auto miss = static_cast<float>(params_.miss_log_odds);
  const std::size_t beams = scan.ranges_m.size();
  struct Return {
    bool traced = false;  // a reading: a return or none within range
    bool valid = false;   // a return
    double x = 0.0, y = 0.0;
  };
  const auto beam_return = [&](std::size_t b, Cell* from, Cell* to) {
    Return r;
    const double raw = static_cast<double>(scan.ranges_m[b]);
    if (std::isnan(raw)) return r;
    const bool returned = std::isfinite(raw) && raw <= params_.max_range_m;
    const double range =
        returned ? std::max(raw, scan.range_min_m) : std::min(scan.range_max_m, params_.max_range_m);
    if (!(range >= 0.0) || !std::isfinite(range)) return r;
    const double a = scan.beam_angle_rad(b, heading_rad);
    const double ca = std::cos(a), sa = std::sin(a);
    r.x = x_m + (ring_radius_m + range) * ca;
    r.y = y_m + (ring_radius_m + range) * sa;
    if (from != nullptr) *from = cell_of(x_m + ring_radius_m * ca, y_m + ring_radius_m * sa);
    if (to != nullptr) *to = cell_of(r.x, r.y);
    r.traced = true;
    r.valid = returned;
    return r;
  };
  // Misses: each beam's way out to its return (a no-return beam ends in a miss).
  for (std::size_t b = 0; b < beams; ++b) {
    Cell from, to;
    const Return r = beam_return(b, &from, &to);
    if (r.traced) trace(from, to, miss, r.valid ? 0.0F : miss);
  }
  // Hits, then the joins between neighbouring returns (the ring closes when
  // its beams go all round).
  const bool ring = beams > 2 && std::abs(static_cast<double>(beams) * scan.angle_increment_rad -
                                          2.0 * std::numbers::pi) < 1e-6;
  Return previous = beams > 0 && ring ? beam_return(beams - 1, nullptr, nullptr) : Return{};
  for (std::size_t b = 0; b < beams; ++b) {
    Cell to;
    const Return r = beam_return(b, nullptr, &to);
    if (!r.valid) {
      previous = r;
      continue;
    }
    if (inside(to)) {
      update(to, hit);
      record_point(to, r.x, r.y);
    }
    if (previous.valid && params_.join_m > 0.0 &&
        std::hypot(r.x - previous.x, r.y - previous.y) < params_.join_m) {
      trace(cell_of(previous.x, previous.y), to, hit, 0.0F);
    }
    previous = r;
  }
}

// One line of Felzenszwalb & Huttenlocher's squared Euclidean distance
// transform: the lower envelope of the parabolas (q - v)^2 + f_[v].
void OccupancyMemory::transform_1d(std::size_t count) noexcept {
  const auto parabola_meet = [this](std::size_t q, std::size_t v) {
    const auto qd = static_cast<double>(q), vd = static_cast<double>(v);
    return ((f_[q] + qd * qd) - (f_[v] + vd * vd)) / (2.0 * (qd - vd));
  };
  std::size_t k = 0;
  v_[0] = 0;
  z_[0] = -std::numeric_limits<double>::infinity();
  z_[1] = std::numeric_limits<double>::infinity();
  for (std::size_t q = 1; q < count; ++q) {
    double s = parabola_meet(q, v_[k]);
    while (s <= z_[k]) {  // z_[0] = -inf ends it
      --k;
      s = parabola_meet(q, v_[k]);
    }
    ++k;
    v_[k] = q;
    z_[k] = s;
    z_[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (std::size_t q = 0; q < count; ++q) {
    while (z_[k + 1] < static_cast<double>(q)) ++k;
    const double dq = static_cast<double>(q) - static_cast<double>(v_[k]);
    d_[q] = dq * dq + f_[v_[k]];
    arg_[q] = v_[k];
  }
}

// The first pass of the transform for one column (along j): the distance in
// rows to the nearest occupied cell of the column, and which row it is —
// for a binary map two sweeps, down then up (ties: the upper row); none
// beyond the horizon. Rows as floats (exact: at most 4096); kUnreachedRows:
// none. Where an entry changed, its row is marked for the second pass.
void OccupancyMemory::column_pass(std::size_t i) noexcept {
  const auto n = static_cast<std::size_t>(n_);
  float above = kUnreachedRows;
  std::uint32_t above_row = 0;
  for (std::size_t j = 0; j < n; ++j) {
    if (log_odds_[j * n + i] > 0.0F) {
      column_rows_[j] = 0.0F;
      column_nearest_[j] = static_cast<std::uint32_t>(j);
    } else if (above < kUnreachedRows) {
      column_rows_[j] = above + 1.0F;
      column_nearest_[j] = above_row;
    } else {
      column_rows_[j] = kUnreachedRows;
      column_nearest_[j] = 0;
    }
    above = column_rows_[j];
    above_row = column_nearest_[j];
  }
  for (std::size_t j = n - 1; j-- > 0;) {
    if (column_rows_[j + 1] + 1.0F < column_rows_[j]) {
      column_rows_[j] = column_rows_[j + 1] + 1.0F;
      column_nearest_[j] = column_nearest_[j + 1];
    }
  }
  const auto horizon = static_cast<float>(horizon_);
  const int column = static_cast<int>(i);
  for (std::size_t j = 0; j < n; ++j) {
    if (column_rows_[j] > horizon) {
      column_rows_[j] = kUnreachedRows;
      column_nearest_[j] = 0;
    }
    const std::size_t c = j * n + i;
    if (first_rows_[c] != column_rows_[j] || nearest_row_[c] != column_nearest_[j]) {
      first_rows_[c] = column_rows_[j];
      nearest_row_[c] = column_nearest_[j];
      changed_lo_[j] = std::min(changed_lo_[j], column);
      changed_hi_[j] = std::max(changed_hi_[j], column);
    }
  }
}

// The second pass (along i) for the cells [from, to] of row j: the nearest
// occupied cell is (column arg, the row nearest in that column), found on
// the lower envelope of the columns within the horizon of those cells —
// the candidates that can be nearest within it (farther ones are kFar
// anyway); the clearance is measured to the return recorded in it.
void OccupancyMemory::row_pass(std::size_t j, int from, int to) noexcept {
  const auto n = static_cast<std::size_t>(n_);
  const auto first = static_cast<std::size_t>(std::max(0, from - horizon_));
  const auto last = static_cast<std::size_t>(std::min(n_ - 1, to + horizon_));
  const std::size_t count = last - first + 1;
  for (std::size_t q = 0; q < count; ++q) {
    const double rows = static_cast<double>(first_rows_[j * n + first + q]);
    f_[q] = rows >= 1.0e6 ? kUnreached : rows * rows;
  }
  transform_1d(count);
  for (auto i = static_cast<std::size_t>(from); i <= static_cast<std::size_t>(to); ++i) {
    const std::size_t q = i - first;
    nearest_column_[j * n + i] = d_[q] > horizon2_ || d_[q] >= 0.5 * kUnreached
                                     ? kNoColumn
                                     : static_cast<std::uint16_t>(first + arg_[q]);
  }
  row_points(j, from, to);
}

// The clearances of the cells [from, to] of row j from the nearest cells
// the second pass found: all they need when only the points recorded in
// those cells moved.
void OccupancyMemory::row_points(std::size_t j, int from, int to) noexcept {
  const auto n = static_cast<std::size_t>(n_);
  for (auto i = static_cast<std::size_t>(from); i <= static_cast<std::size_t>(to); ++i) {
    const std::uint16_t oi = nearest_column_[j * n + i];
    if (oi == kNoColumn) {
      clearance_[j * n + i] = kFar;
      continue;
    }
    const std::size_t oj = nearest_row_[j * n + oi];
    const std::uint16_t pt = point_[oj * n + oi];
    const double px = static_cast<double>(oi) + static_cast<double>(pt >> 8) / 256.0;
    const double py = static_cast<double>(oj) + static_cast<double>(pt & 0xFF) / 256.0;
    const double dx = static_cast<double>(i) + 0.5 - px, dy = static_cast<double>(j) + 0.5 - py;
    clearance_[j * n + i] = static_cast<float>(std::sqrt(dx * dx + dy * dy) * res_);
  }
}

// Incremental: only what the changes since the last call can reach. A
// column is passed again when one of its cells turned occupied or free; in
// a row whose first-pass entries changed, the cells within the horizon of
// those columns get the second pass again; a cell that kept its state but
// recorded a new point is remeasured from the cells within the horizon of
// it that may have it as their nearest (the rows whose nearest in its
// column is that cell). Each piece is the computation the whole window
// does, on the same inputs — the nearest cell within the horizon is among
// the columns each piece looks at — so the result is the whole transform's,
// bit for bit (NavOccupancy.IncrementalClearanceIsTheWholeTransform).
void OccupancyMemory::update_clearance() noexcept {
  const auto n = static_cast<std::size_t>(n_);
  const bool whole = whole_dirty_;
  for (std::size_t i = 0; i < n; ++i) {
    if (whole || column_dirty_[i] != 0) column_pass(i);
    column_dirty_[i] = 0;
  }
  if (!whole) {
    for (const Cell& c : moved_) {
      if (!occupied(c)) continue;  // turned free: its column was passed again
      const auto oi = static_cast<std::size_t>(c.i);
      const auto oj = static_cast<std::uint32_t>(c.j);
      const int lo = std::max(0, c.i - horizon_), hi = std::min(n_ - 1, c.i + horizon_);
      const auto mark = [&](std::size_t j) {
        points_lo_[j] = std::min(points_lo_[j], lo);
        points_hi_[j] = std::max(points_hi_[j], hi);
      };
      // Within the horizon the column's entries are reached, so "nearest
      // row is oj" is not the unreached entry's 0.
      for (std::size_t j = oj;
           j < n && nearest_row_[j * n + oi] == oj && first_rows_[j * n + oi] < kUnreachedRows; ++j) {
        mark(j);
      }
      for (std::size_t j = oj;
           j-- > 0 && nearest_row_[j * n + oi] == oj && first_rows_[j * n + oi] < kUnreachedRows;) {
        mark(j);
      }
    }
  }
  moved_.clear();
  for (std::size_t j = 0; j < n; ++j) {
    if (whole) {
      row_pass(j, 0, n_ - 1);
    } else {
      int from = n_, to = -1;
      if (changed_lo_[j] <= changed_hi_[j]) {
        from = std::max(0, changed_lo_[j] - horizon_);
        to = std::min(n_ - 1, changed_hi_[j] + horizon_);
        row_pass(j, from, to);
      }
      // Points moved outside what the second pass just remeasured.
      const int lo = points_lo_[j], hi = points_hi_[j];
      if (lo <= hi && to < from) {
        row_points(j, lo, hi);
      } else if (lo <= hi) {
        if (lo < from) row_points(j, lo, std::min(hi, from - 1));
        if (hi > to) row_points(j, std::max(lo, to + 1), hi);
      }
    }
    changed_lo_[j] = points_lo_[j] = n_;
    changed_hi_[j] = points_hi_[j] = -1;
  }
  whole_dirty_ = false;
}

}  // namespace fzm::navigator
