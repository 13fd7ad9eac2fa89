#pragma once
// A small world of moving circles and wall segments seen by a simulated
// sensor ring (exact ray casts), for the tracker's tests and the navigator's
// tracking tests without DDS or the simulator.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "fzm/navigator/scan.hpp"

namespace fzm::navigator::moving_world {

using Eigen::Vector2d;

struct Circle {
  Vector2d centre;
  double radius;
  Vector2d velocity = Vector2d::Zero();
  Vector2d at(double t) const { return centre + t * velocity; }
};
struct Segment {
  Vector2d a, b;
};
struct World {
  std::vector<Circle> circles;
  std::vector<Segment> walls;
};

// Distance along the unit ray o + s u to the first surface, +inf if none.
inline double cast(const World& w, double t, const Vector2d& o, const Vector2d& u) {
  double best = std::numeric_limits<double>::infinity();
  for (const Circle& c : w.circles) {
    const Vector2d m = o - c.at(t);
    const double b = m.dot(u), cc = m.squaredNorm() - c.radius * c.radius;
    const double disc = b * b - cc;
    if (disc < 0) continue;
    const double s = -b - std::sqrt(disc);
    if (s >= 0) best = std::min(best, s);
  }
  for (const Segment& sg : w.walls) {
    const Vector2d e = sg.b - sg.a;
    const double den = u.x() * e.y() - u.y() * e.x();
    if (std::abs(den) < 1e-12) continue;
    const Vector2d d = sg.a - o;
    const double s = (d.x() * e.y() - d.y() * e.x()) / den;
    const double q = (d.x() * u.y() - d.y() * u.x()) / den;
    if (s >= 0 && q >= 0 && q <= 1) best = std::min(best, s);
  }
  return best;
}

struct Ring {
  int beams = 16;
  double ring_radius = 0.35;
  double range_max = 5.0;
};

// A ring scan as fzm-sim publishes it: beams from -pi, CCW, readings are
// clearances from the ring, +inf beyond range_max.
struct Scan {
  std::vector<float> ranges;
  ScanView view;
};
inline Scan scan(const World& w, double t, const Vector2d& robot, double heading, const Ring& ring) {
  Scan s;
  s.ranges.resize(static_cast<std::size_t>(ring.beams));
  const double inc = 2 * std::numbers::pi / ring.beams;
  for (int i = 0; i < ring.beams; ++i) {
    const double a = heading - std::numbers::pi + i * inc;
    const Vector2d u(std::cos(a), std::sin(a));
    const double r = cast(w, t, robot + ring.ring_radius * u, u);
    s.ranges[static_cast<std::size_t>(i)] =
        r <= ring.range_max ? static_cast<float>(r) : std::numeric_limits<float>::infinity();
  }
  s.view = {-std::numbers::pi, inc, 0.02, ring.range_max, s.ranges};
  return s;
}

}  // namespace fzm::navigator::moving_world
