#pragma once
/// @file
/// Points and vectors of the plane. SI units (metres), REP-103 frames
/// (x forward, y left, counter-clockwise positive). One type for the
/// simulator, the navigator and the planner: the operators are hidden
/// friends, so `v * s` and `s * v` both work and ADL finds dot()/norm()
/// from any namespace that names Vec2.

#include <cmath>

namespace fzm::geometry {

/// A point or a vector in some frame.
struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  friend Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
  friend Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
  friend Vec2 operator*(Vec2 a, double s) { return {a.x * s, a.y * s}; }
  // Multiplication of doubles commutes exactly, so both spellings give the same bits.
  friend Vec2 operator*(double s, Vec2 a) { return a * s; }
  friend bool operator==(Vec2, Vec2) = default;
};

inline double dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
/// z component of a x b: positive when b is counter-clockwise of a.
inline double cross(Vec2 a, Vec2 b) {
  return a.x * b.y - a.y * b.x;
}
inline double norm(Vec2 a) {
  return std::hypot(a.x, a.y);
}
inline double distance(Vec2 a, Vec2 b) {
  return norm(a - b);
}
/// a turned counter-clockwise by angle (rad).
inline Vec2 rotate(Vec2 a, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * a.x - s * a.y, s * a.x + c * a.y};
}
/// The unit vector at angle theta (rad) from the x axis.
inline Vec2 heading(double theta) {
  return {std::cos(theta), std::sin(theta)};
}

}  // namespace fzm::geometry
