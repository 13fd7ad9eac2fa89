#pragma once
// Pedestrian-like moving obstacles: the social-force model of Helbing &
// Molnar (Phys. Rev. E 51, 4282, 1995) with the anisotropy of Helbing,
// Farkas & Vicsek (Nature 407, 487, 2000) and the explicit collision
// prediction of Zanlungo, Ikeda & Kanda (EPL 93, 68005, 2011). A walker
// relaxes toward its desired velocity (its next waypoint at its desired
// speed) and is pushed away from other walkers and robots by a force that
// falls off exponentially with their separation at the moment of closest
// approach (now, for one that is not approaching), and from static
// surfaces by one that falls off with the gap. Why the prediction: with the
// circular force alone two walkers meeting head-on push along the line
// between them and walk into each other (measured: 0.27 m centre to
// centre, two radii 0.5 m); predicted, the push points sideways early.
// docs/sim.md, "Moving obstacles", gives the parameters.

#include <cstddef>
#include <span>

#include "fzm/sim/world.hpp"
#include "fzm/sim/world_model.hpp"

namespace fzm::sim {

// Per unit mass (accelerations), so that no walker's mass need be invented.
struct SocialForceParams {
  double relaxation_s = 0.5;         // tau: reaching the desired velocity
  double agent_strength_mps2 = 2.0;  // A: push of another walker or a robot at contact
  double agent_range_m = 0.4;        // B: its fall-off length
  double prediction_s = 3.0;         // the closest approach is looked for this far ahead at most
  double wall_strength_mps2 = 3.0;   // push of a static surface at contact
  double wall_range_m = 0.1;         // its fall-off length
  double anisotropy = 0.3;           // lambda: weight of what is behind (1: all around)
  double max_accel_mps2 = 5.0;       // the sum of the forces capped at this
  double max_speed_factor = 1.3;     // speed capped at this times the desired speed
  double arrive_m = 0.5;             // a waypoint counts as reached within this
  double agent_cutoff_m = 4.0;       // neighbours farther than this (centre to centre) are ignored
  double wall_cutoff_m = 1.0;        // surfaces farther than this (gap) are ignored
};

// Where a moving obstacle is and what it is doing. For a scripted one only
// position and velocity are used (taken from its script each step).
struct MoverState {
  Vec2 position;
  Vec2 velocity;
  std::size_t target = 0;       // index of the waypoint walked to
  double standing_until_s = 0;  // standing at a waypoint until then
  bool done = false;            // reached the last waypoint of an open path
};

// Something a walker keeps away from: another walker or a robot.
struct Neighbour {
  Vec2 position;
  double radius_m = 0.0;
  Vec2 velocity;
};

// The state of `mover` at time 0.
MoverState initial_mover_state(const MovingObstacle& mover);

// The walker's acceleration at time t_s (its desired velocity's relaxation
// plus the repulsions); `others` excludes the walker itself; `statics` are
// the bodies it must not walk into (walls, obstacles, closed doors).
Vec2 social_force(const MovingObstacle& mover, const MoverState& state, double t_s,
                  std::span<const Neighbour> others, std::span<const Body* const> statics,
                  const SocialForceParams& params = {});

// Advances the walker by dt_s from t_s (semi-implicit Euler: velocity from
// the force, capped, then position), then moves its target on when reached.
void step_pedestrian(const MovingObstacle& mover, MoverState& state, double t_s, double dt_s,
                     std::span<const Neighbour> others, std::span<const Body* const> statics,
                     const SocialForceParams& params = {});

// The point of a body's footprint nearest p (p itself when inside).
Vec2 nearest_point(const Body& body, Vec2 p);

}  // namespace fzm::sim
