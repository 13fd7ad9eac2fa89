#pragma once
// Small controllers built in code, whose outputs can be worked out by hand,
// to check the navigator's bindings and logic independently of the shipped
// rule bases.
#include <string>
#include <vector>

#include "fzm/fuzzy/controller.hpp"
#include "fzm/navigator/controllers.hpp"
#include "fzm/navigator/params.hpp"

namespace fzm::navigator::testing {

inline fuzzy::InputVariable whole_range(const std::string& name, double lo, double hi) {
  return fuzzy::InputVariable{name, "", "", lo, hi, false, {{"any", fuzzy::Rectangle{lo, hi}, {}}}};
}

// One rule, first order: out = sum(coefficients[i] * input_i) + constant
// over the inputs in the order given (names and ranges).
inline fuzzy::Model linear_model(const std::vector<fuzzy::InputVariable>& inputs, const std::string& output,
                                 std::vector<double> coefficients, double constant) {
  fuzzy::Model m;
  m.kind = fuzzy::EngineKind::Sugeno;
  m.inputs = inputs;
  fuzzy::OutputVariable z{output, "", "", -1e6, 1e6};
  z.default_value = 0.0;
  z.terms = {{"lin", fuzzy::Linear{std::move(coefficients), constant}, {}}};
  m.outputs = {z};
  fuzzy::Rule r;
  for (std::size_t i = 0; i < inputs.size(); ++i) r.antecedents.push_back({i, 0});
  r.consequents = {{0, 0}};
  m.rules = {r};
  return m;
}

// Steering in degrees: delta_theta = k_theta * theta + k_d * d + k_gamma * gamma,
// inputs declared in the order (obstacle_angle, distance, goal_angle) to
// check that the binding goes by name.
inline fuzzy::Model steering_linear(double k_d, double k_theta, double k_gamma) {
  return linear_model({whole_range("obstacle_angle", -180, 180), whole_range("distance", 0, 4),
                       whole_range("goal_angle", -180, 180)},
                      "steering", {k_gamma, k_d, k_theta}, 0.0);
}

// Velocity: delta_v = k_d * d + k_g * d_g + c, inputs (goal_distance, distance).
inline fuzzy::Model velocity_linear(double k_d, double k_g, double c) {
  return linear_model({whole_range("goal_distance", 0, 20), whole_range("distance", 0, 4)}, "acceleration",
                      {k_g, k_d}, c);
}

inline SteeringBinding steering_binding() {
  SteeringBinding b;
  b.file = "<steering-test>";
  b.angle_unit = AngleUnit::kDegrees;
  return b;
}
// Output per step, so the test values are the speed changes themselves.
inline VelocityBinding velocity_binding() {
  VelocityBinding b;
  b.file = "<velocity-test>";
  b.distance_input = "distance";
  b.output_unit = SpeedChangeUnit::kPerStep;
  return b;
}

// Goal seeking without obstacles: delta_theta = -theta (turn onto the goal
// line in one step), velocity constant +0.05 m/s per step.
inline ControllerSet seek_controllers(double dv = 0.05) {
  return ControllerSet{SteeringController(fuzzy::Controller(steering_linear(0, -1, 0)), steering_binding()),
                       VelocityController(fuzzy::Controller(velocity_linear(0, 0, dv)), velocity_binding())};
}

inline NavigatorParams test_params() {
  NavigatorParams p;
  p.source = "<test>";
  p.steering = steering_binding();
  p.velocity = velocity_binding();
  p.creep_speed_mps = 0.0;
  return p;
}

}  // namespace fzm::navigator::testing
