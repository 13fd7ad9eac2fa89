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
}

void OccupancyMemory::clear() noexcept {
  std::fill(log_odds_.begin(), log_odds_.end(), 0.0F);
  std::fill(clearance_.begin(), clearance_.end(), kFar);
  anchored_ = false;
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
}

void OccupancyMemory::update(Cell c, float delta) noexcept {
  float& l = log_odds_[index(c)];
  const bool was = l > 0.0F;
  l = std::clamp(l + delta, static_cast<float>(params_.min_log_odds),
                 static_cast<float>(params_.max_log_odds));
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
  point_[index(c)] = static_cast<std::uint16_t>(sub(x_m, origin_i_, c.i) << 8 | sub(y_m, origin_j_, c.j));
}

void OccupancyMemory::mark(Cell c, bool occupied) noexcept {
  if (!inside(c)) return;
  point_[index(c)] = kCentre;
  log_odds_[index(c)] = static_cast<float>(occupied ? params_.max_log_odds : params_.min_log_odds);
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
    const double a = heading_rad + scan.angle_min_rad + static_cast<double>(b) * scan.angle_increment_rad;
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

void OccupancyMemory::update_clearance() noexcept {
  const auto n = static_cast<std::size_t>(n_);
  // Columns (along j): the distance in rows to the nearest occupied cell of
  // each column, and which row it is — the first pass of the transform,
  // which for a binary map is two sweeps (down, then up) over whole rows at
  // a time instead of a lower envelope per column. Rows as floats in
  // scratch_ (exact: at most 4096); kUnreachedRows: none in the column.
  constexpr float kUnreachedRows = 1.0e6F;
  for (std::size_t j = 0; j < n; ++j) {
    const float* above = j > 0 ? &scratch_[(j - 1) * n] : nullptr;
    const std::uint32_t* above_row = j > 0 ? &nearest_row_[(j - 1) * n] : nullptr;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t c = j * n + i;
      if (log_odds_[c] > 0.0F) {
        scratch_[c] = 0.0F;
        nearest_row_[c] = static_cast<std::uint32_t>(j);
      } else if (above != nullptr && above[i] < kUnreachedRows) {
        scratch_[c] = above[i] + 1.0F;
        nearest_row_[c] = above_row[i];
      } else {
        scratch_[c] = kUnreachedRows;
        nearest_row_[c] = 0;
      }
    }
  }
  for (std::size_t j = n - 1; j-- > 0;) {
    const float* below = &scratch_[(j + 1) * n];
    const std::uint32_t* below_row = &nearest_row_[(j + 1) * n];
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t c = j * n + i;
      if (below[i] + 1.0F < scratch_[c]) {
        scratch_[c] = below[i] + 1.0F;
        nearest_row_[c] = below_row[i];
      }
    }
  }
  // Rows (along i): the nearest occupied cell overall is (column arg_[i],
  // the row nearest in that column); the clearance is measured to the
  // return recorded in it.
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t i = 0; i < n; ++i) {
      const double rows = static_cast<double>(scratch_[j * n + i]);
      f_[i] = rows >= 1.0e6 ? kUnreached : rows * rows;
    }
    transform_1d(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (d_[i] >= 0.5 * kUnreached) {
        clearance_[j * n + i] = kFar;
        continue;
      }
      const std::size_t oi = arg_[i], oj = nearest_row_[j * n + oi];
      const std::uint16_t pt = point_[oj * n + oi];
      const double px = static_cast<double>(oi) + static_cast<double>(pt >> 8) / 256.0;
      const double py = static_cast<double>(oj) + static_cast<double>(pt & 0xFF) / 256.0;
      const double dx = static_cast<double>(i) + 0.5 - px, dy = static_cast<double>(j) + 0.5 - py;
      clearance_[j * n + i] = static_cast<float>(std::sqrt(dx * dx + dy * dy) * res_);
    }
  }
}

}  // namespace fzm::navigator
