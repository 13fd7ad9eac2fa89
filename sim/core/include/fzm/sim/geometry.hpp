#pragma once
// Plane geometry used by the simulator core: points, poses, angles, and the
// 2D ray / segment primitives the sensors and the world-building need.

#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

namespace fzm::sim {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
  Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  Vec2 operator*(double s) const { return {x * s, y * s}; }
  bool operator==(const Vec2&) const = default;
};

inline double dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
// z component of a x b: positive when b is counter-clockwise of a.
inline double cross(Vec2 a, Vec2 b) {
  return a.x * b.y - a.y * b.x;
}
inline double norm(Vec2 a) {
  return std::hypot(a.x, a.y);
}
inline Vec2 rotate(Vec2 a, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * a.x - s * a.y, s * a.x + c * a.y};
}

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;  // rad, CCW from the x axis
  Vec2 position() const { return {x, y}; }
  // A point given in this pose's frame, in the parent frame.
  Vec2 apply(Vec2 local) const { return position() + rotate(local, theta); }
  bool operator==(const Pose2&) const = default;
};

// Wraps to (-pi, pi].
inline double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}
inline double deg2rad(double d) {
  return d * std::numbers::pi / 180.0;
}
inline double rad2deg(double r) {
  return r * 180.0 / std::numbers::pi;
}

// Distance along a ray (origin o, unit direction d) to a circle, if it is hit
// at t >= 0. A ray starting inside the circle hits at t = 0.
std::optional<double> ray_circle(Vec2 o, Vec2 d, Vec2 centre, double radius);
// Distance along a ray to the segment [a, b], if hit at t >= 0.
std::optional<double> ray_segment(Vec2 o, Vec2 d, Vec2 a, Vec2 b);
// Distance along a ray to a closed polygon (vertices in order); a ray
// starting inside hits at t = 0.
std::optional<double> ray_polygon(Vec2 o, Vec2 d, const std::vector<Vec2>& polygon);
// True when p is inside (or on) the closed polygon.
bool point_in_polygon(Vec2 p, const std::vector<Vec2>& polygon);
// True when the polygon (in order) is convex and counter-clockwise.
bool is_convex_ccw(const std::vector<Vec2>& polygon);

}  // namespace fzm::sim
