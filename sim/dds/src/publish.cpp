// SimNode's publishing: the scenario's goals, each step's samples, the world
// and collision events, through the conversions in convert.hpp.
#include <spdlog/spdlog.h>

#include <chrono>

#include "convert.hpp"
#include "endpoints.hpp"
#include "fzm/dds/lockstep_msg.hpp"

namespace fzm::sim {

namespace topics = dds::topics;

void SimNode::publish_goals() {
  // Stamped as written answering step 0: step 0's manifest names them, so
  // a controller's first answer waits for its goal instead of racing it.
  for (const auto& g : sim_->scenario().goals) {
    if (const auto* rg = std::get_if<RobotGoal>(&g)) {
      auto m = convert::to_msg(*rg);
      m.origin(dds::to_msg(ledger_.stamp(topics::kLocalGoal.spec.name, rg->robot_id, 0)));
      endpoints_->local_goal.write(m);
    } else if (const auto* ag = std::get_if<ArmGoal>(&g)) {
      auto m = convert::to_msg(*ag);
      m.origin(dds::to_msg(ledger_.stamp(topics::kArmTarget.spec.name, ag->arm_id, 0)));
      endpoints_->arm_target.write(m);
    } else {
      const auto& mg = std::get<MissionGoal>(g);
      auto m = convert::to_msg(mg);
      m.origin(dds::to_msg(ledger_.stamp(topics::kNavRequest.spec.name, mg.robot_id, 0)));
      endpoints_->nav_request.write(m);
    }
  }
}

void SimNode::publish_step(bool with_clock, bool running) {
  const std::uint64_t k = sim_->step();
  const std::int64_t t = sim_->time_ns();
  if (stamped_step_ != k) {
    // Once per step: a resend repeats these origins, and readers drop it.
    for (const auto& r : sim_->robots())
      state_origin_[r.spec().id] = ledger_.stamp(topics::kMobileState.spec.name, r.spec().id, k);
    for (const auto& a : sim_->arms())
      arm_origin_[a.spec().id] = ledger_.stamp(topics::kArmState.spec.name, a.spec().id, k);
    stamped_step_ = k;
  }
  if (with_clock) {
    msg::Clock c;
    c.step(k);
    c.sim_time_ns(t);
    c.dt_s(static_cast<double>(sim_->dt_ns()) * 1e-9);
    c.mode(sim_->scenario().clock.mode == ClockMode::kLockstep ? msg::CLOCK_MODE_LOCKSTEP
                                                               : msg::CLOCK_MODE_REALTIME);
    c.running(running);
    if (sim_->scenario().clock.mode == ClockMode::kLockstep) {
      const lockstep::Manifest m = step_manifest();
      for (const auto& p : m.participants()) c.participants().push_back(p);
      c.manifest(dds::to_msg(m.marks()));
    }
    endpoints_->clock.write(c);
  }
  RangeScanData scan;
  for (std::size_t i = 0; i < sim_->robots().size(); ++i) {
    const auto& r = sim_->robots()[i];
    auto state = convert::mobile_state(r, k, t);
    state.origin(dds::to_msg(state_origin_[r.spec().id]));
    endpoints_->mobile_state.write(state);
    sim_->scan(i, scan);
    endpoints_->scan.write(convert::range_scan(r.spec().id, scan, k, t));
  }
  for (std::size_t i = 0; i < sim_->arms().size(); ++i) {
    const auto& a = sim_->arms()[i];
    auto state = convert::arm_state(a, k, t);
    state.origin(dds::to_msg(arm_origin_[a.spec().id]));
    endpoints_->arm_state.write(state);
    endpoints_->proximity.write(convert::link_proximity(a, sim_->proximity(i), k, t));
  }
}

void SimNode::publish_world() {
  msg::WorldObstacles w;
  w.step(sim_->step());
  w.stamp_ns(sim_->time_ns());
  w.origin(dds::to_msg(ledger_.stamp(topics::kWorld.spec.name, "", sim_->step())));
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

void SimNode::publish_safety_events(const std::vector<SafetyEventData>& events) {
  if (events.empty()) return;
  const auto wall_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                           std::chrono::system_clock::now().time_since_epoch())
                           .count();
  for (const auto& e : events) {
    endpoints_->safety.write(convert::to_msg(e, wall_ns));
    const auto& t = e.transition;
    spdlog::warn("step {}: {}: {} ({}): speed {:.3f}, {:.3f} m since its last command, {:.3f} s after it",
                 e.step, e.subject, to_string(t.kind), t.reason, t.speed, t.distance_m, t.since_command_s);
  }
}

}  // namespace fzm::sim
