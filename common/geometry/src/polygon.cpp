#include "fzm/geometry/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

// The simulator's state hash depends on these bits: change a formula here
// (or its operation order) only on purpose.

namespace fzm::geometry {

Vec2 closest_on_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  if (len2 <= 0.0) return a;
  const double t = std::clamp(dot(p - a, ab) / len2, 0.0, 1.0);
  return a + t * ab;
}

double distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  return distance(p, closest_on_segment(p, a, b));
}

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

std::optional<double> ray_polygon(Vec2 o, Vec2 d, std::span<const Vec2> poly) {
  if (point_in_polygon(o, poly)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    if (auto t = ray_segment(o, d, poly[i], poly[(i + 1) % poly.size()]); t && *t < best) best = *t;
  }
  if (best == std::numeric_limits<double>::infinity()) return std::nullopt;
  return best;
}

bool point_in_polygon(Vec2 p, std::span<const Vec2> poly) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2 a = poly[i], b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) inside = !inside;
  }
  return inside;
}

bool is_convex_ccw(std::span<const Vec2> poly) {
  if (poly.size() < 3) return false;
  double area2 = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()], c = poly[(i + 2) % poly.size()];
    if (cross(b - a, c - b) < -1e-12) return false;
    area2 += cross(a, b);
  }
  return area2 > 0.0;
}

double signed_area(std::span<const Vec2> polygon) {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vec2 a = polygon[i];
    const Vec2 b = polygon[(i + 1) % polygon.size()];
    twice += a.x * b.y - b.x * a.y;
  }
  return 0.5 * twice;
}

double distance_to_boundary(std::span<const Vec2> polygon, Vec2 p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    best = std::min(best, distance_to_segment(p, polygon[i], polygon[(i + 1) % polygon.size()]));
  }
  return best;
}

Vec2 centroid(std::span<const Vec2> polygon) {
  if (polygon.empty()) return {};
  const double area = signed_area(polygon);
  if (std::abs(area) < 1e-12) {
    Vec2 sum;
    for (const Vec2 v : polygon) sum = sum + v;
    return (1.0 / static_cast<double>(polygon.size())) * sum;
  }
  double cx = 0.0;
  double cy = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vec2 a = polygon[i];
    const Vec2 b = polygon[(i + 1) % polygon.size()];
    const double a_cross_b = a.x * b.y - b.x * a.y;
    cx += (a.x + b.x) * a_cross_b;
    cy += (a.y + b.y) * a_cross_b;
  }
  return {cx / (6.0 * area), cy / (6.0 * area)};
}

}  // namespace fzm::geometry
