#pragma once
// The arm controller closed around the simulator's core in one process, no
// DDS: the same lockstep as fzm-sim + fzm-arm (sense step k, command step k,
// advance), for fast behaviour checks and for tracing while tuning.
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "fzm/arm/session.hpp"
#include "fzm/sim/loader.hpp"
#include "fzm/sim/simulation.hpp"

namespace fzm::arm::testing {

struct LoopResult {
  bool goals_met = false;
  std::uint64_t steps = 0;
  std::uint32_t collisions = 0;
  double min_clearance_m = std::numeric_limits<double>::infinity();
  double final_distance_rad = 0.0;
  MotionState final_state = MotionState::kIdle;
  std::string state_hash;  ///< the simulation's, as fzm-sim's summary gives it
  std::vector<std::vector<double>> trajectory;
};

using Tracer =
    std::function<void(std::uint64_t step, const std::vector<double>& q, const std::vector<LinkSense>& s,
                       const StepOutput& out, std::span<const UnitTrace> trace)>;

/// scan_horizon_m > 0 replaces every arm's scan_horizon_m of the scenario
/// (the horizon-against-universe runs of docs/arm.md).
inline LoopResult run_closed_loop(const std::string& scenario_file, const ArmParams& params,
                                  const Tracer& tracer = {}, double scan_horizon_m = 0.0) {
  sim::Scenario scenario = sim::load_scenario_file(scenario_file);
  if (scan_horizon_m > 0.0) {
    for (auto& a : scenario.world.arms) a.scan_horizon_m = scan_horizon_m;
  }
  const sim::ArmGoal goal = std::get<sim::ArmGoal>(scenario.goals.at(0));
  sim::Simulation simulation(std::move(scenario));
  ArmFactory factory(params);
  ArmSession session = factory.make_session();
  session.set_target({1, goal.joints_rad, goal.tolerance_rad});
  const std::size_t arm = static_cast<std::size_t>(simulation.arm_index(goal.arm_id));
  LoopResult r;
  for (;;) {
    simulation.begin_step();
    const auto& scans = simulation.proximity(arm);
    std::vector<LinkSense> senses;
    for (const auto& s : scans) {
      senses.push_back({s.left_detected, s.left_m, s.right_detected, s.right_m});
      if (s.left_detected) r.min_clearance_m = std::min(r.min_clearance_m, -s.left_m);
      if (s.right_detected) r.min_clearance_m = std::min(r.min_clearance_m, s.right_m);
    }
    const std::vector<double> q = simulation.arms()[arm].position();
    r.trajectory.push_back(q);
    const StepOutput out = session.step({simulation.step(), simulation.time_ns(), q, senses});
    if (tracer) tracer(simulation.step(), q, senses, out, session.trace());
    r.final_distance_rad = out.distance_rad;
    r.final_state = out.state;
    if (simulation.end_reason()) break;
    simulation.command_arm(arm, {simulation.step(), out.tau, params.command_validity_s});
    simulation.advance();
  }
  r.goals_met = simulation.all_goals_met();
  r.steps = simulation.step();
  r.collisions = simulation.collision_count();
  r.state_hash = sim::Simulation::hex(simulation.state_hash());
  return r;
}

}  // namespace fzm::arm::testing
