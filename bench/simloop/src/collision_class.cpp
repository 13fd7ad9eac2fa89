#include "fzm/navigator/collision_class.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fzm::navigator::collision {

using geometry::Vec2;

const char* to_string(CollisionClass c) {
  switch (c) {
    case CollisionClass::kAtFault:
      return "at fault";
    case CollisionClass::kNotAtFault:
      return "not at fault";
    case CollisionClass::kUnavoidable:
      return "unavoidable";
  }
  return "?";
}

namespace {

// The mover at step k: recorded, or carried on at its last velocity.
Vec2 mover_at(const MotionHistory& h, std::size_t k) {
  const auto& m = h.mover_position;
  if (k < m.size()) return m[k];
  if (m.size() < 2) return m.back();
  const Vec2 per_step = m.back() - m[m.size() - 2];
  return m.back() + per_step * static_cast<double>(k - (m.size() - 1));
}

double gap(const MotionHistory& h, std::size_t k, Vec2 robot, const RobotLimits& limits) {
  return geometry::norm(robot - mover_at(h, k)) - limits.radius_m - h.mover_radius_m;
}

}  // namespace

std::size_t warning_step(const MotionHistory& h, std::size_t step, const RobotLimits& limits,
                         const EscapeOptions& options) {
  const auto back = static_cast<std::size_t>(std::llround(options.lookback_s / h.dt_s));
  const std::size_t earliest = step > back ? step - back : 0;
  std::size_t w = step;
  while (w > earliest && gap(h, w - 1, h.robot_position[w - 1], limits) <= limits.sensor_range_m) --w;
  return w;
}

bool escape_possible(const MotionHistory& h, std::size_t step, const RobotLimits& limits,
                     const EscapeOptions& options) {
  const std::size_t w = warning_step(h, step, limits, options);
  const auto after = static_cast<std::size_t>(std::llround(options.horizon_after_s / h.dt_s));
  const double dv_max = limits.max_accel_mps2 * h.dt_s;
  if (gap(h, w, h.robot_position[w], limits) <= 0.0) return false;  // touching when first seen
  for (int k = -1; k < options.directions; ++k) {
    Vec2 target{0.0, 0.0};  // k = -1: brake
    if (k >= 0) {
      const double a = 2.0 * std::numbers::pi * k / options.directions;
      target = Vec2{std::cos(a), std::sin(a)} * limits.max_speed_mps;
    }
    Vec2 p = h.robot_position[w], v = h.robot_velocity[w];
    bool clear = true;
    for (std::size_t i = w + 1; i <= step + after && clear; ++i) {
      Vec2 dv = target - v;
      const double n = geometry::norm(dv);
      if (n > dv_max) dv = dv * (dv_max / n);
      v = v + dv;
      const double s = geometry::norm(v);
      if (s > limits.max_speed_mps) v = v * (limits.max_speed_mps / s);
      p = p + v * h.dt_s;
      clear = gap(h, i, p, limits) > 0.0;
    }
    if (clear) return true;
  }
  return false;
}

CollisionClass classify_mover_collision(const MotionHistory& h, std::size_t step, const RobotLimits& limits,
                                        const EscapeOptions& options) {
  if (!escape_possible(h, step, limits, options)) return CollisionClass::kUnavoidable;
  const Vec2 to_mover = h.mover_position[step] - h.robot_position[step];
  const double d = geometry::norm(to_mover);
  const double closing = d > 0.0 ? geometry::dot(h.robot_velocity[step], to_mover) / d : 0.0;
  return closing > 0.05 ? CollisionClass::kAtFault : CollisionClass::kNotAtFault;
}

}  // namespace fzm::navigator::collision
