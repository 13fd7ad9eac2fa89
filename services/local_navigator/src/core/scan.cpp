#include "fzm/navigator/scan.hpp"

#include <cmath>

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
  best.angle_rad = wrap_angle(scan.angle_min_rad + static_cast<double>(best_i) * scan.angle_increment_rad);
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
    const double a = scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad;
    if (std::abs(wrap_angle(a - direction_rad)) > half_width_rad) continue;
    const double r = usable_range(scan.ranges_m[i], scan.range_min_m);
    if (r < best) best = r;
  }
  return best;
}

}  // namespace fzm::navigator
