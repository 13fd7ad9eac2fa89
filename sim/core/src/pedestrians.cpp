#include "fzm/sim/pedestrians.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fzm::sim {

MoverState initial_mover_state(const MovingObstacle& mover) {
  MoverState s;
  s.position = mover.path.front();
  s.target = mover.path.size() > 1 ? 1 : 0;
  s.done = mover.path.size() < 2;
  return s;
}

Vec2 nearest_point(const Body& body, Vec2 p) {
  if (body.shape.kind == ShapeKind::kCylinder) {
    const Vec2 c = body.pose.position();
    const Vec2 d = p - c;
    const double n = norm(d);
    if (n <= body.shape.radius_m) return p;
    return c + d * (body.shape.radius_m / n);
  }
  const std::vector<Vec2> outline = body.shape.outline(body.pose);
  if (outline.empty() || geometry::point_in_polygon(p, outline)) return p;
  Vec2 best = outline.front();
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const Vec2 q = geometry::closest_on_segment(p, outline[i], outline[(i + 1) % outline.size()]);
    const double d = norm(q - p);
    if (d < best_d) {
      best_d = d;
      best = q;
    }
  }
  return best;
}

namespace {

// The velocity the walker wants: toward its target at its desired speed,
// or zero while it waits, stands or has arrived.
Vec2 desired_velocity(const MovingObstacle& m, const MoverState& s, double t_s) {
  if (s.done || t_s < m.start_delay_s || t_s < s.standing_until_s || m.speed_mps <= 0.0) return {0.0, 0.0};
  const Vec2 to = m.path[s.target] - s.position;
  const double d = norm(to);
  if (d <= 1e-9) return {0.0, 0.0};
  return to * (m.speed_mps / d);
}

// Anisotropy: full weight for what lies ahead, `lambda` for what is behind.
double sight_weight(Vec2 heading, Vec2 from_walker_to_other, double lambda) {
  const double h = norm(heading), o = norm(from_walker_to_other);
  if (h <= 1e-9 || o <= 1e-9) return 1.0;
  const double cos_phi = dot(heading, from_walker_to_other) / (h * o);
  return lambda + (1.0 - lambda) * 0.5 * (1.0 + cos_phi);
}

}  // namespace

Vec2 social_force(const MovingObstacle& m, const MoverState& s, double t_s, std::span<const Neighbour> others,
                  std::span<const Body* const> statics, const SocialForceParams& p) {
  const Vec2 want = desired_velocity(m, s, t_s);
  Vec2 a = (want - s.velocity) * (1.0 / p.relaxation_s);
  const Vec2 heading = norm(s.velocity) > 1e-6 ? s.velocity : want;
  const double r = m.shape.radius_m;
  Vec2 push{0.0, 0.0};
  for (const Neighbour& o : others) {
    const Vec2 away = s.position - o.position;
    const double d = norm(away);
    if (d > p.agent_cutoff_m || d <= 1e-9) continue;
    // Separation at the closest approach within the prediction horizon
    // (the present one when they are not closing in).
    const Vec2 closing = s.velocity - o.velocity;
    const double c2 = dot(closing, closing);
    const double t = c2 > 1e-12 ? std::clamp(-dot(away, closing) / c2, 0.0, p.prediction_s) : 0.0;
    Vec2 apart = away + closing * t;
    double da = norm(apart);
    if (da <= 1e-6) {  // dead centre: step to the walker's right of its heading, as people do
      apart = norm(heading) > 1e-9 ? Vec2{heading.y, -heading.x} : away;
      da = norm(apart);
    }
    const double f = p.agent_strength_mps2 * std::exp((r + o.radius_m - std::min(d, da)) / p.agent_range_m);
    push = push + apart * (f * sight_weight(heading, away * -1.0, p.anisotropy) / da);
  }
  a = a + push;
  for (const Body* b : statics) {
    const Vec2 q = nearest_point(*b, s.position);
    const Vec2 away = s.position - q;
    const double d = norm(away);
    if (d <= 1e-9 || d - r > p.wall_cutoff_m) continue;  // inside: no direction to push in
    a = a + away * (p.wall_strength_mps2 * std::exp((r - d) / p.wall_range_m) / d);
  }
  const double n = norm(a);
  return n > p.max_accel_mps2 ? a * (p.max_accel_mps2 / n) : a;
}

void step_pedestrian(const MovingObstacle& m, MoverState& s, double t_s, double dt_s,
                     std::span<const Neighbour> others, std::span<const Body* const> statics,
                     const SocialForceParams& p) {
  const Vec2 a = social_force(m, s, t_s, others, statics, p);
  s.velocity = s.velocity + a * dt_s;
  const double cap = p.max_speed_factor * m.speed_mps;
  const double v = norm(s.velocity);
  if (v > cap) s.velocity = v > 0.0 ? s.velocity * (cap / v) : Vec2{0.0, 0.0};
  s.position = s.position + s.velocity * dt_s;
  if (s.done || norm(m.path[s.target] - s.position) > p.arrive_m) return;
  s.standing_until_s = t_s + dt_s + m.dwell_at(s.target);
  if (s.target + 1 < m.path.size()) {
    ++s.target;
  } else if (m.loop) {
    s.target = 0;
  } else {
    s.done = true;
  }
}

}  // namespace fzm::sim
