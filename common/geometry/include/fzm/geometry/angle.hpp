#pragma once
/// @file
/// Angles: radians everywhere inside the code, counter-clockwise positive
/// (REP-103); degrees only at the edges (files, command lines, printouts).

#include <cmath>
#include <numbers>

namespace fzm::geometry {

/// Wraps an angle to (-pi, pi]: pi stays pi, -pi becomes pi.
inline double wrap_angle(double a) noexcept {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

inline constexpr double deg2rad(double d) noexcept {
  return d * std::numbers::pi / 180.0;
}
inline constexpr double rad2deg(double r) noexcept {
  return r * 180.0 / std::numbers::pi;
}

}  // namespace fzm::geometry
