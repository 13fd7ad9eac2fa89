#include "fzm/sim/geometry.hpp"

#include <limits>

namespace fzm::sim {

std::optional<double> ray_circle(Vec2 o, Vec2 d, Vec2 centre, double radius) {
  const Vec2 f = o - centre;
  const double c = dot(f, f) - radius * radius;
  if (c <= 0.0) return 0.0;  // starts inside
  const double b = dot(f, d);
  if (b > 0.0) return std::nullopt;  // pointing away
  const double disc = b * b - c;
  if (disc < 0.0) return std::nullopt;
  return -b - std::sqrt(disc);
}

std::optional<double> ray_segment(Vec2 o, Vec2 d, Vec2 a, Vec2 b) {
  const Vec2 e = b - a;
  const double denom = cross(d, e);
  if (std::abs(denom) < 1e-15) return std::nullopt;  // parallel: the adjacent edges decide
  const Vec2 w = a - o;
  const double t = cross(w, e) / denom;
  const double u = cross(w, d) / denom;
  if (t < 0.0 || u < 0.0 || u > 1.0) return std::nullopt;
  return t;
}

bool point_in_polygon(Vec2 p, const std::vector<Vec2>& poly) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2 a = poly[i], b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) inside = !inside;
  }
  return inside;
}

std::optional<double> ray_polygon(Vec2 o, Vec2 d, const std::vector<Vec2>& poly) {
  if (point_in_polygon(o, poly)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    if (auto t = ray_segment(o, d, poly[i], poly[(i + 1) % poly.size()]); t && *t < best) best = *t;
  }
  if (best == std::numeric_limits<double>::infinity()) return std::nullopt;
  return best;
}

bool is_convex_ccw(const std::vector<Vec2>& poly) {
  if (poly.size() < 3) return false;
  double area2 = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()], c = poly[(i + 2) % poly.size()];
    if (cross(b - a, c - b) < -1e-12) return false;
    area2 += cross(a, b);
  }
  return area2 > 0.0;
}

}  // namespace fzm::sim
