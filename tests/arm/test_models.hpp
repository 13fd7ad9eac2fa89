#pragma once
// Small hand-built link units whose outputs can be worked out by hand
// (the shipped controllers are checked separately).
#include "fzm/arm/controller.hpp"
#include "fzm/fuzzy/controller.hpp"

namespace fzm::arm::testing {

// Δθ terms: left (target CCW) LeftShoulder(-1, 0), contact Triangle(-1, 0, 1),
// right (target CW) RightShoulder(0, 1), range [-3, 3].
inline fuzzy::InputVariable delta_input() {
  return fuzzy::InputVariable{"delta_theta",
                              "",
                              "rad",
                              -3.0,
                              3.0,
                              false,
                              {{"left", fuzzy::LeftShoulder{-1, 0}, {}},
                               {"contact", fuzzy::Triangle{-1, 0, 1}, {}},
                               {"right", fuzzy::RightShoulder{0, 1}, {}}}};
}

// Distance terms over [-0.5, 0.5]: far_left LeftShoulder(-0.2, -0.1),
// close_left Trapezoid(-0.2, -0.1, 0, 0), close_right Trapezoid(0, 0, 0.1, 0.2),
// far_right RightShoulder(0.1, 0.2).
inline fuzzy::InputVariable distance_input(const std::string& name) {
  return fuzzy::InputVariable{name,
                              "",
                              "m",
                              -0.5,
                              0.5,
                              false,
                              {{"far_left", fuzzy::LeftShoulder{-0.2, -0.1}, {}},
                               {"close_left", fuzzy::Trapezoid{-0.2, -0.1, 0.0, 0.0}, {}},
                               {"close_right", fuzzy::Trapezoid{0.0, 0.0, 0.1, 0.2}, {}},
                               {"far_right", fuzzy::RightShoulder{0.1, 0.2}, {}}}};
}

enum Out : std::size_t { kL = 0, kR, kLB, kRB, kNil };
enum Dt : std::size_t { kTargetLeft = 0, kContact, kTargetRight };
enum D : std::size_t { kFarLeft = 0, kCloseLeft, kCloseRight, kFarRight };

// Output values: L +0.3, R -0.3, LB +1, RB -1, nil 0 (Eq. (5) weighted average).
inline fuzzy::OutputVariable tau_output() {
  fuzzy::OutputVariable tau{"tau", "", "", -1.0, 1.0};
  tau.default_value = 0.0;
  tau.terms = {{"L", fuzzy::Triangle{0.0, 0.3, 0.6}, 0.3},
               {"R", fuzzy::Triangle{-0.6, -0.3, 0.0}, -0.3},
               {"LB", fuzzy::Triangle{0.5, 1.0, 1.0}, 1.0},
               {"RB", fuzzy::Triangle{-1.0, -1.0, -0.5}, -1.0},
               {"nil", fuzzy::Triangle{-0.1, 0.0, 0.1}, 0.0}};
  return tau;
}

// The distal (or only) link: IF d is D AND Δθ is T THEN tau.
//   target left : far_left L, close_left RB, close_right LB, far_right L
//   contact     : nil
//   target right: far_left R, close_left RB, close_right LB, far_right R
inline fuzzy::Model distal_unit() {
  fuzzy::Model m;
  m.name = "test-distal";
  m.kind = fuzzy::EngineKind::Mamdani;
  m.inputs = {delta_input(), distance_input("distance")};
  m.outputs = {tau_output()};
  const std::size_t table[3][4] = {{kL, kRB, kLB, kL}, {kNil, kNil, kNil, kNil}, {kR, kRB, kLB, kR}};
  for (std::size_t t = 0; t < 3; ++t) {
    for (std::size_t d = 0; d < 4; ++d) m.rules.push_back({{{0, t}, {1, d}}, {{0, table[t][d]}}, 1.0});
  }
  return m;
}

// A proximal unit of a 2-link arm: inputs Δθ_1, d_1, d_2. The distal
// link's distance takes over when it is close: d_2 close_left -> RB,
// d_2 close_right -> LB (for any d_1 and Δθ); otherwise the distal table on d_1.
inline fuzzy::Model proximal_unit() {
  fuzzy::Model m = distal_unit();
  m.name = "test-proximal";
  m.inputs.push_back(distance_input("distal_distance_2"));
  std::vector<fuzzy::Rule> rules;
  for (const auto& r : m.rules) {
    for (const std::size_t d2 : {std::size_t{kFarLeft}, std::size_t{kFarRight}}) {
      auto q = r;
      q.antecedents.push_back({2, d2});
      rules.push_back(q);
    }
  }
  for (std::size_t t = 0; t < 3; ++t) {
    for (std::size_t d = 0; d < 4; ++d) {
      rules.push_back({{{0, t}, {1, d}, {2, kCloseLeft}}, {{0, kRB}}, 1.0});
      rules.push_back({{{0, t}, {1, d}, {2, kCloseRight}}, {{0, kLB}}, 1.0});
    }
  }
  m.rules = rules;
  return m;
}

inline ArmController one_link(ControllerOptions options = {}) {
  std::vector<LinkUnit> units;
  units.emplace_back(fuzzy::Controller(distal_unit()), 0, 1, "distal");
  return ArmController(std::move(units), options);
}

inline ArmController two_links(ControllerOptions options = {}) {
  std::vector<LinkUnit> units;
  units.emplace_back(fuzzy::Controller(proximal_unit()), 0, 2, "proximal");
  units.emplace_back(fuzzy::Controller(distal_unit()), 1, 2, "distal");
  return ArmController(std::move(units), options);
}

inline LinkSense nothing() {
  return LinkSense{};
}
inline LinkSense left_at(double d) {
  return LinkSense{true, d, false, 0.5};
}
inline LinkSense right_at(double d) {
  return LinkSense{false, -0.5, true, d};
}
inline LinkSense both(double l, double r) {
  return LinkSense{true, l, true, r};
}

}  // namespace fzm::arm::testing
