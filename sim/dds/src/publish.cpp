// SimNode's publishing: the scenario's goals, each step's samples, the world
// and collision events, through the conversions in convert.hpp.
#include <spdlog/spdlog.h>

#include "convert.hpp"
#include "endpoints.hpp"

namespace fzm::sim {

void SimNode::publish_goals() {
  for (const auto& g : sim_->scenario().goals) {
    if (const auto* rg = std::get_if<RobotGoal>(&g)) {
      endpoints_->local_goal.write(convert::to_msg(*rg));
    } else if (const auto* ag = std::get_if<ArmGoal>(&g)) {
      endpoints_->arm_target.write(convert::to_msg(*ag));
    } else {
      endpoints_->nav_request.write(convert::to_msg(std::get<MissionGoal>(g)));
    }
  }
}

void SimNode::publish_step(bool with_clock, bool running) {
  const std::uint64_t k = sim_->step();
  const std::int64_t t = sim_->time_ns();
  if (with_clock) {
    msg::Clock c;
    c.step(k);
    c.sim_time_ns(t);
    c.dt_s(static_cast<double>(sim_->dt_ns()) * 1e-9);
    c.mode(sim_->scenario().clock.mode == ClockMode::kLockstep ? msg::CLOCK_MODE_LOCKSTEP
                                                               : msg::CLOCK_MODE_REALTIME);
    c.running(running);
    endpoints_->clock.write(c);
  }
  RangeScanData scan;
  for (std::size_t i = 0; i < sim_->robots().size(); ++i) {
    const auto& r = sim_->robots()[i];
    endpoints_->mobile_state.write(convert::mobile_state(r, k, t));
    sim_->scan(i, scan);
    endpoints_->scan.write(convert::range_scan(r.spec().id, scan, k, t));
  }
  for (std::size_t i = 0; i < sim_->arms().size(); ++i) {
    const auto& a = sim_->arms()[i];
    endpoints_->arm_state.write(convert::arm_state(a, k, t));
    endpoints_->proximity.write(convert::link_proximity(a, sim_->proximity(i), k, t));
  }
}

void SimNode::publish_world() {
  msg::WorldObstacles w;
  w.step(sim_->step());
  w.stamp_ns(sim_->time_ns());
  for (const Body* b : sim_->model().bodies()) {
    if (b->kind == BodyKind::kRobot) continue;
    w.obstacles().push_back(convert::to_msg(*b));
  }
  for (const auto& g : sim_->gateways()) w.gateways().push_back(convert::to_msg(g));
  endpoints_->world.write(w);
}

void SimNode::publish_collisions(const std::vector<CollisionEventData>& events) {
  for (const auto& e : events) {
    endpoints_->collision.write(convert::to_msg(e));
    spdlog::warn("collision at step {}: {} - {} (penetration {:.3f} m, {} so far)", e.step, e.body_a,
                 e.body_b, e.penetration_m, e.total_count);
  }
}

}  // namespace fzm::sim
