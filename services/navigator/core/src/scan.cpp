#include "fzm/navigator/scan.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fzm/navigator/conventions.hpp"

namespace fzm::navigator {

NearestObstacle nearest_obstacle(const ScanView& scan, double radius_m) noexcept {
  NearestObstacle best;
  const std::size_t n = scan.ranges_m.size();
  double best_r = std::numeric_limits<double>::infinity();
  std::size_t best_i = n;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = usable_range(scan.ranges_m[i], scan.range_min_m);
    // NaN compares false: skipped without a branch of its own.
    if (r < best_r) {
      best_r = r;
      best_i = i;
    }
  }
  if (best_i == n || !(best_r <= radius_m)) return best;
  best.detected = true;
  best.distance_m = best_r;
  best.beam = best_i;
  best.angle_rad = geometry::wrap_angle(scan.beam_angle_rad(best_i));
  return best;
}

ScanProblem check_scan(const ScanView& scan) noexcept {
  if (scan.ranges_m.empty()) return ScanProblem::kEmpty;
  if (!std::isfinite(scan.angle_min_rad) || !std::isfinite(scan.angle_increment_rad) ||
      !std::isfinite(scan.range_min_m) || !(scan.range_max_m > 0.0)) {
    return ScanProblem::kBadGeometry;
  }
  if (scan.ranges_m.size() > 1 && !(scan.angle_increment_rad > 0.0)) return ScanProblem::kBadGeometry;
  return ScanProblem::kNone;
}

double min_range_in_sector(const ScanView& scan, double direction_rad, double half_width_rad) noexcept {
  double best = std::numeric_limits<double>::infinity();
  const std::size_t n = scan.ranges_m.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double a = scan.beam_angle_rad(i);
    if (std::abs(geometry::wrap_angle(a - direction_rad)) > half_width_rad) continue;
    const double r = usable_range(scan.ranges_m[i], scan.range_min_m);
    if (r < best) best = r;
  }
  return best;
}

namespace {

// Travel along +x before a disc of radius w centred on the moving centre
// touches the point (f, l) (direction frame); +inf when never; points behind
// the centre are ignored.
double contact(double f, double l, double w) noexcept {
  if (f <= 0.0 || std::abs(l) >= w) return std::numeric_limits<double>::infinity();
  return std::max(0.0, f - std::sqrt(w * w - l * l));
}

}  // namespace

double free_run(const ScanView& scan, const FreeRunGeometry& g, double direction_rad, double max_m) noexcept {
  const std::size_t n = scan.ranges_m.size();
  double best = max_m;
  const double c = std::cos(direction_rad), s = std::sin(direction_rad);
  // A full ring: the last beam neighbours the first.
  const bool closed = n > 2 && std::abs(static_cast<double>(n) * scan.angle_increment_rad -
                                        2.0 * std::numbers::pi) < 0.5 * scan.angle_increment_rad;
  bool have_prev = false;
  double pf = 0.0, pl = 0.0, first_f = 0.0, first_l = 0.0;
  bool first_valid = false;
  auto join = [&](double af, double al, double bf, double bl) {
    const double len = std::hypot(bf - af, bl - al);
    if (!(len < g.join_m)) return;
    const int k = static_cast<int>(std::ceil(len / 0.1));
    for (int j = 1; j < k; ++j) {
      const double u = static_cast<double>(j) / k;
      best = std::min(best, contact(af + u * (bf - af), al + u * (bl - al), g.half_width_m));
    }
  };
  for (std::size_t i = 0; i < n; ++i) {
    const double r = usable_range(scan.ranges_m[i], scan.range_min_m);
    if (!std::isfinite(r)) {  // NaN or no return: nothing to join across
      have_prev = false;
      continue;
    }
    const double a = scan.beam_angle_rad(i);
    const double rho = g.ring_radius_m + r;
    const double x = rho * std::cos(a), y = rho * std::sin(a);
    const double f = x * c + y * s, l = -x * s + y * c;  // rotated into the direction frame
    best = std::min(best, contact(f, l, g.half_width_m));
    if (have_prev) join(pf, pl, f, l);
    if (i == 0) {
      first_valid = true;
      first_f = f;
      first_l = l;
    }
    have_prev = true;
    pf = f;
    pl = l;
  }
  if (closed && have_prev && first_valid) join(pf, pl, first_f, first_l);
  return std::max(0.0, best);
}

}  // namespace fzm::navigator
