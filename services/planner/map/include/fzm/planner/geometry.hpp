#pragma once
// Plane geometry of the planner's sector frames. SI units, radians,
// counter-clockwise angles positive (REP-103).

#include <cmath>
#include <numbers>

namespace fzm::planner {

/// A point or vector in a sector's frame.
struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  friend Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
  friend Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
  friend Vec2 operator*(double k, Vec2 a) { return {k * a.x, k * a.y}; }
  friend bool operator==(Vec2, Vec2) = default;
};

inline double dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
inline double norm(Vec2 a) {
  return std::hypot(a.x, a.y);
}
inline double distance(Vec2 a, Vec2 b) {
  return norm(a - b);
}
inline Vec2 heading(double theta) {
  return {std::cos(theta), std::sin(theta)};
}

/// Wraps an angle to (-pi, pi].
inline double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

/// A planar pose; also used as the rigid transform "frame F seen from frame P"
/// (position of F's origin and rotation of F's x axis, both in P).
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  Vec2 position() const { return {x, y}; }
  friend bool operator==(const Pose2&, const Pose2&) = default;
};

/// T_ab * p: maps a point given in frame b into frame a, where t = pose of b in a.
inline Vec2 apply(const Pose2& t, Vec2 p) {
  const double c = std::cos(t.theta);
  const double s = std::sin(t.theta);
  return {t.x + c * p.x - s * p.y, t.y + s * p.x + c * p.y};
}

/// Composition T_ac = T_ab * T_bc.
inline Pose2 compose(const Pose2& ab, const Pose2& bc) {
  const Vec2 p = apply(ab, bc.position());
  return {p.x, p.y, wrap_angle(ab.theta + bc.theta)};
}

/// Inverse T_ba of T_ab.
inline Pose2 inverse(const Pose2& ab) {
  const double c = std::cos(ab.theta);
  const double s = std::sin(ab.theta);
  return {-(c * ab.x + s * ab.y), s * ab.x - c * ab.y, wrap_angle(-ab.theta)};
}

inline double deg_to_rad(double deg) {
  return deg * std::numbers::pi / 180.0;
}
inline double rad_to_deg(double rad) {
  return rad * 180.0 / std::numbers::pi;
}

}  // namespace fzm::planner
