// The parameter file (config/navigator.yaml), declared once: the table below
// gives the reading (unknown keys are errors, so a misspelt field is not
// silently ignored), the ranges, the cross-field rules, --list-params and
// the table in docs/navigator.md. Every error names the file, the line and
// the field.
#include "fzm/navigator/params.hpp"

#include <cmath>
#include <numbers>

#include "fzm/config/params.hpp"
#include "fzm/navigator/conventions.hpp"

namespace fzm::navigator {

namespace {

using Table = config::ParamTable<NavigatorParams, ParamError>;
using P = NavigatorParams;

// The navigator has always taken on/off and yes/no for its switches.
const std::vector<config::Choice<bool>> kSwitch = {{"true", true},       {"false", false},
                                                   {"on", true, true},   {"yes", true, true},
                                                   {"off", false, true}, {"no", false, true}};

std::string name_a_behaviour(const std::string& id) {
  return id.empty() ? "must name a behaviour" : "";
}

Table make_table() {
  Table t;
  // --- the controllers and how their variables bind to the navigator's quantities
  t.param("steering.file", &P::steering, &SteeringBinding::file)
      .required()
      .doc("steering controller file (chapter Table 2), relative to the parameter file");
  t.param("steering.inputs.distance", &P::steering, &SteeringBinding::distance_input)
      .doc("its input fed d (m)");
  t.param("steering.inputs.goal_angle", &P::steering, &SteeringBinding::goal_angle_input)
      .doc("its input fed θ = α − β");
  t.param("steering.inputs.obstacle_angle", &P::steering, &SteeringBinding::obstacle_angle_input)
      .doc("its input fed γ");
  t.param("steering.output", &P::steering, &SteeringBinding::output).doc("its output, Δθ (CCW +)");
  t.choice<AngleUnit>("steering.angle_unit",
                      {{"rad", AngleUnit::kRadians},
                       {"deg", AngleUnit::kDegrees},
                       {"radians", AngleUnit::kRadians, true},
                       {"degrees", AngleUnit::kDegrees, true}},
                      &P::steering, &SteeringBinding::angle_unit)
      .doc("unit of θ, γ and Δθ in that file");
  t.param("velocity.file", &P::velocity, &VelocityBinding::file)
      .required()
      .doc("velocity controller file (chapter Table 3), relative to the parameter file");
  t.param("velocity.inputs.distance", &P::velocity, &VelocityBinding::distance_input)
      .doc("its input fed d (m)");
  t.param("velocity.inputs.goal_distance", &P::velocity, &VelocityBinding::goal_distance_input)
      .doc("its input fed d_g (m)");
  t.param("velocity.output", &P::velocity, &VelocityBinding::output).doc("its output, the change of speed");
  t.choice<SpeedChangeUnit>(
       "velocity.output_unit",
       {{"per_second", SpeedChangeUnit::kPerSecond}, {"per_step", SpeedChangeUnit::kPerStep}}, &P::velocity,
       &VelocityBinding::output_unit)
      .doc("per_second: the output is m/s² (Δv = output × dt); per_step: m/s this step");
  t.param("velocity.output_scale", &P::velocity, &VelocityBinding::output_scale)
      .positive()
      .doc("multiplies the output (after the unit)");
  t.param("velocity.obstacle_sector_deg", &P::velocity, &VelocityBinding::obstacle_sector_deg)
      .unit("deg")
      .above(0)
      .at_most(360)
      .doc(
          "full width of the frontal sector whose nearest obstacle is the velocity controller's d; 360: all");
  t.param("behaviors.seek", &P::seek_behavior).doc("behaviour id while seeking the goal (behavior.hpp)");
  t.param("behaviors.escape", &P::escape, &EscapeParams::behavior)
      .doc("behaviour id of the escape, when escape.enabled: plan or wall_follow");
  // --- speed
  t.choice<SpeedMode>("speed_mode",
                      {{"steering_velocity", SpeedMode::kFuzzy},
                       {"steering_only", SpeedMode::kConstant},
                       {"fuzzy", SpeedMode::kFuzzy, true},
                       {"constant", SpeedMode::kConstant, true}},
                      &P::speed_mode)
      .doc("both controllers (Fig. 9 b) or steering at a constant speed (Fig. 9 a)");
  t.param("constant_speed_mps", &P::constant_speed_mps)
      .unit("m/s")
      .positive()
      .doc("steering_only: cruise speed (capped by the goal's)");
  // --- what the controllers are fed
  t.param("footprint_radius_m", &P::footprint_radius_m)
      .unit("m")
      .positive()
      .at_most(10)
      .doc("radius of the sensor ring = the footprint (the escape's free-space checks)");
  t.param("scan_radius_m", &P::scan_radius_m)
      .unit("m")
      .positive()
      .doc("radius of the scan cylinder, as clearance from the ring");
  t.param("distance_offset_m", &P::distance_offset_m)
      .unit("m")
      .doc("added to the measured clearance to give d");
  t.param("no_obstacle.distance_m", &P::no_obstacle_distance_m)
      .unit("m")
      .positive()
      .unset_word("auto")
      .doc("d fed when nothing is in the cylinder; auto: the top of the controllers' distance universe");
  t.param("no_obstacle.angle_deg", &P::no_obstacle_angle_rad)
      .unit("deg")
      .stored_as(geometry::deg2rad, geometry::rad2deg)
      .doc("γ fed then (far_left, as Table 2)");
  // --- limits and timing
  t.param("arrival_tolerance_m", &P::arrival_tolerance_m)
      .unit("m")
      .positive()
      .doc("when the goal's own tolerance is <= 0");
  t.param("default_max_speed_mps", &P::default_max_speed_mps)
      .unit("m/s")
      .positive()
      .doc("when the goal's max speed is <= 0");
  t.param("creep_speed_mps", &P::creep_speed_mps)
      .unit("m/s")
      .non_negative()
      .doc("steering_velocity: floor on speed while not arrived and the front is free");
  t.param("creep_clearance_m", &P::creep_clearance_m)
      .unit("m")
      .non_negative()
      .doc("front clearance needed to creep");
  t.param("max_delta_heading_deg", &P::max_delta_heading_rad)
      .unit("deg")
      .stored_as(geometry::deg2rad, geometry::rad2deg)
      .above(0)
      .at_most(180)
      .doc("per step, before the robot's own limits");
  t.param("max_delta_speed_mps", &P::max_delta_speed_mps)
      .unit("m/s")
      .positive()
      .doc("per step, before the robot's own limits");
  t.param("default_dt_s", &P::default_dt_s).unit("s").positive().doc("step length until fzm/sim/clock tells");
  t.param("input_deadline_s", &P::input_deadline_s)
      .unit("s")
      .positive()
      .doc("wall clock: a step's state and scan must both arrive within this");
  t.param("command_valid_for_s", &P::command_valid_for_s)
      .unit("s")
      .above(0)
      .at_most(60)
      .doc("DriveCommand.valid_for_s");
  // --- turn commitment
  t.choice<bool>("commit.enabled", kSwitch, &P::commit, &CommitParams::enabled)
      .doc("keep the first turn direction while an obstacle blocks the way");
  t.param("commit.distance_m", &P::commit, &CommitParams::distance_m)
      .unit("m")
      .positive()
      .doc("an obstacle this close ...");
  t.param("commit.sector_deg", &P::commit, &CommitParams::sector_rad)
      .unit("deg")
      .stored_as(geometry::deg2rad, geometry::rad2deg)
      .above(0)
      .at_most(360)
      .doc("... within this frontal sector (full width) blocks");
  t.param("commit.min_turn_deg", &P::commit, &CommitParams::min_turn_rad)
      .unit("deg")
      .stored_as(geometry::deg2rad, geometry::rad2deg)
      .non_negative()
      .doc("a decision is a turn at least this large");
  t.param("commit.halted_speed_mps", &P::commit, &CommitParams::halted_speed_mps)
      .unit("m/s")
      .non_negative()
      .doc("below this speed any close obstacle blocks");
  // --- stuck
  t.param("stuck.window_s", &P::stuck, &StuckParams::window_s)
      .unit("s")
      .positive()
      .doc("no progress for this long (simulated time): stuck");
  t.param("stuck.min_progress_m", &P::stuck, &StuckParams::min_progress_m)
      .unit("m")
      .positive()
      .doc("progress = the best distance to the goal improving by this much");
  t.param("stuck.halted_s", &P::stuck, &StuckParams::halted_s)
      .unit("s")
      .non_negative()
      .doc("halted this long short of the goal: stuck at once; 0: off");
  t.param("stuck.halted_speed_mps", &P::stuck, &StuckParams::halted_speed_mps)
      .unit("m/s")
      .non_negative()
      .doc("halted = below this speed");
  // --- escape (both behaviours)
  t.choice<bool>("escape.enabled", kSwitch, &P::escape, &EscapeParams::enabled)
      .doc(
          "escape from local minima when stuck (off: no escape; config/navigator_chapter.yaml turns every "
          "addition off)");
  t.param("escape.speed_mps", &P::escape, &EscapeParams::speed_mps)
      .unit("m/s")
      .positive()
      .doc("escape speed");
  t.param("escape.leave_margin_m", &P::escape, &EscapeParams::leave_margin_m)
      .unit("m")
      .non_negative()
      .doc("leave when this much closer to the goal than where the escape began");
  t.param("escape.max_duration_s", &P::escape, &EscapeParams::max_duration_s)
      .unit("s")
      .positive()
      .doc("give up (stuck) after this long ...");
  t.param("escape.stall_s", &P::escape, &EscapeParams::stall_s)
      .unit("s")
      .non_negative()
      .doc("... or when not stall_distance_m from where it was stall_s ago; 0: off");
  t.param("escape.stall_distance_m", &P::escape, &EscapeParams::stall_distance_m)
      .unit("m")
      .positive()
      .doc("see stall_s");
  // --- escape plan: a rolling occupancy grid and A*
  using Q = PlanParams;
  t.param("escape.plan.resolution_m", &P::escape, &EscapeParams::plan, &Q::resolution_m)
      .unit("m")
      .positive()
      .doc("grid cell edge");
  t.param("escape.plan.window_m", &P::escape, &EscapeParams::plan, &Q::window_m)
      .unit("m")
      .positive()
      .doc("edge of the square grid that rolls with the robot (8 to 4096 cells)");
  t.param("escape.plan.max_range_m", &P::escape, &EscapeParams::plan, &Q::max_range_m)
      .unit("m")
      .positive()
      .doc("readings beyond this are not mapped");
  t.param("escape.plan.inscribed_margin_m", &P::escape, &EscapeParams::plan, &Q::inscribed_margin_m)
      .unit("m")
      .non_negative()
      .doc("cells nearer an obstacle than footprint + this cannot hold the robot");
  t.param("escape.plan.inflation_m", &P::escape, &EscapeParams::plan, &Q::inflation_m)
      .unit("m")
      .non_negative()
      .doc("paths pay extra within this beyond the inscribed radius ...");
  t.param("escape.plan.cost_weight", &P::escape, &EscapeParams::plan, &Q::cost_weight)
      .non_negative()
      .doc("... up to (1 + this) times the length");
  t.param("escape.plan.replan_s", &P::escape, &EscapeParams::plan, &Q::replan_s)
      .unit("s")
      .positive()
      .doc("the path is searched again this often (and when blocked)");
  t.param("escape.plan.carrot_m", &P::escape, &EscapeParams::plan, &Q::carrot_m)
      .unit("m")
      .positive()
      .doc("steer at the path point this far ahead");
  t.param("escape.plan.leave_clearance_m", &P::escape, &EscapeParams::plan, &Q::leave_clearance_m)
      .unit("m")
      .non_negative()
      .doc("leave when the map's straight line to the goal keeps inscribed + this");
  t.choice<bool>("escape.plan.background", kSwitch, &P::escape, &EscapeParams::plan, &Q::background)
      .doc("search on a worker thread; the next step takes the path up (false: inside the step)");
  // --- escape wall_follow: boundary following
  t.choice<int>("escape.side", {{"auto", 0}, {"left", +1}, {"right", -1}}, &P::escape, &EscapeParams::side)
      .doc("auto: the side the free space towards the goal says");
  t.param("escape.pass_clearance_m", &P::escape, &EscapeParams::pass_clearance_m)
      .unit("m")
      .non_negative()
      .doc("passable = the footprint grown by this is free");
  t.param("escape.wall_distance_m", &P::escape, &EscapeParams::wall_distance_m)
      .unit("m")
      .positive()
      .doc("clearance kept from the boundary where there is room");
  t.param("escape.look_ahead_m", &P::escape, &EscapeParams::look_ahead_m)
      .unit("m")
      .positive()
      .doc("a direction is followed when it is free this far");
  t.param("escape.follow_radius_m", &P::escape, &EscapeParams::follow_radius_m)
      .unit("m")
      .positive()
      .doc(
          "the boundary is searched within this clearance; the goal's direction must be free this far to "
          "leave");
  t.param("escape.hit_memory_m", &P::escape, &EscapeParams::hit_memory_m)
      .unit("m")
      .non_negative()
      .doc("stuck this near where a recent escape began: the other side; 0: off");
  t.param("escape.loop_radius_m", &P::escape, &EscapeParams::loop_radius_m)
      .unit("m")
      .positive()
      .doc("back within this of the start after 2 m: follow the other side");

  // --- the guard (issue 19; docs/navigator.md "The guard")
  t.choice<bool>("guard.enabled", kSwitch, &P::guard, &GuardParams::enabled)
      .doc(
          "cap every behaviour's speed so that braking stops short of the ring's returns ahead (off: "
          "untouched)");
  t.param("guard.margin_m", &P::guard, &GuardParams::margin_m)
      .unit("m")
      .non_negative()
      .doc("the footprint grown by this must not touch a return");
  t.param("guard.brake_mps2", &P::guard, &GuardParams::brake_mps2)
      .unit("m/s2")
      .positive()
      .doc("deceleration the cap assumes");
  t.param("guard.stop_margin_m", &P::guard, &GuardParams::stop_margin_m)
      .unit("m")
      .non_negative()
      .doc("stop this short of the first return along the direction of travel");
  t.param("guard.look_m", &P::guard, &GuardParams::look_m)
      .unit("m")
      .positive()
      .doc("returns farther along than this do not cap");
  t.param("guard.join_m", &P::guard, &GuardParams::join_m)
      .unit("m")
      .non_negative()
      .doc("neighbouring returns closer together than this are joined (no passing between them)");
  t.param("guard.memory_s", &P::guard, &GuardParams::memory_s)
      .unit("s")
      .non_negative()
      .doc("returns seen this recently count too, where they were seen (0: this step's only)");
  t.param("guard.ahead_closing_mps", &P::guard, &GuardParams::ahead_closing_mps)
      .unit("m/s")
      .non_negative()
      .doc("the speed at which what is ahead may come closer by itself (0: it stands still)");
  t.param("guard.measured_closing_min_mps", &P::guard, &GuardParams::measured_closing_min_mps)
      .unit("m/s")
      .non_negative()
      .doc(
          "a return closing between two scans faster than the robot's own motion explains, by more than "
          "this, caps the robot's speed toward it, wherever it is (0: off)");
  t.param("guard.measured_closing_max_mps", &P::guard, &GuardParams::measured_closing_max_mps)
      .unit("m/s")
      .positive()
      .doc("a closing faster than this is an edge or the ring's sampling of a surface, not a walker");
  t.param("guard.closing_turn_m", &P::guard, &GuardParams::closing_turn_m)
      .unit("m")
      .non_negative()
      .doc(
          "within this clearance a tracked mover or a return closing by itself is not turned toward while "
          "moving (0: off)");
  t.param("guard.unseen_clearance_m", &P::guard, &GuardParams::unseen_clearance_m)
      .unit("m")
      .non_negative()
      .doc(
          "a body may lie unseen between the ring's beams until this near: never faster than braking at "
          "brake_mps2 sheds within it (0: off)");

  // --- tracking moving obstacles (issue 19; docs/navigator.md "Tracking moving obstacles")
  t.choice<bool>("tracking.enabled", kSwitch, &P::tracking, &TrackingParams::enabled)
      .doc(
          "track moving returns, clear movers' trails from the map, predicted clearance to the velocity "
          "controller, yield (off: none of it runs)");
  t.choice<bool>("tracking.predicted_distance", kSwitch, &P::tracking, &TrackingParams::predicted_distance)
      .doc(
          "the nearest mover's predicted clearance (when smaller and its closest approach is ahead) is the "
          "velocity controller's d");
  t.param("tracking.yield_ttc_s", &P::tracking, &TrackingParams::yield_ttc_s)
      .unit("s")
      .non_negative()
      .doc("yield to a mover whose time to collision is at most this ...");
  t.param("tracking.yield_below_speed_mps", &P::tracking, &TrackingParams::yield_below_speed_mps)
      .unit("m/s")
      .non_negative()
      .doc("... while the robot is slower than this (0: never yield)");
  t.param("tracking.yield_speed_mps", &P::tracking, &TrackingParams::yield_speed_mps)
      .unit("m/s")
      .positive()
      .doc("forward speed of the move aside");
  t.param("tracking.yield_reverse_mps", &P::tracking, &TrackingParams::yield_reverse_mps)
      .unit("m/s")
      .non_negative()
      .doc("> 0: back off at up to this speed when the way aside is behind (the one reverse); 0: never");
  t.param("tracking.clear_radius_m", &P::tracking, &TrackingParams::clear_radius_m)
      .unit("m")
      .non_negative()
      .doc("map cells this near a mover's trail and farther than this from it now are forgotten");
  t.param("tracking.clear_trail_s", &P::tracking, &TrackingParams::clear_trail_s)
      .unit("s")
      .non_negative()
      .doc("the trail: the mover's last this long of motion (0: no clearing)");
  t.choice<bool>("tracking.approach_cue", kSwitch, &P::tracking, &TrackingParams::approach_cue)
      .doc(
          "a body closing on the robot before its track is classified moving caps the robot's speed toward "
          "it in the guard, as a mover does");
  t.param("tracking.approach_hold_s", &P::tracking, &TrackingParams::approach_hold_s)
      .unit("s")
      .non_negative()
      .doc("the approach cue is held this long after its track was last seen closing");
  t.param("tracking.tracker.max_range_m", &P::tracking, &TrackingParams::tracker, &TrackerParams::max_range_m)
      .unit("m")
      .positive()
      .doc("returns beyond this (clearance) are not clustered");
  t.param("tracking.tracker.cluster_gap_m", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::cluster_gap_m)
      .unit("m")
      .non_negative()
      .doc("neighbouring returns closer than this join one cluster ...");
  t.param("tracking.tracker.cluster_arc_factor", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::cluster_arc_factor)
      .non_negative()
      .doc("... or than this × the arc between their beams (never across jump_m)");
  t.param("tracking.tracker.jump_m", &P::tracking, &TrackingParams::tracker, &TrackerParams::jump_m)
      .unit("m")
      .positive()
      .doc("a jump in range greater than this between neighbours splits a cluster");
  t.param("tracking.tracker.max_object_extent_m", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::max_object_extent_m)
      .unit("m")
      .positive()
      .doc("clusters wider than this are structure: never tracked");
  t.param("tracking.tracker.foreground_margin_m", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::foreground_margin_m)
      .unit("m")
      .non_negative()
      .doc("a candidate's neighbouring beams see past it by this (or see nothing)");
  t.param("tracking.tracker.line_tolerance_m", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::line_tolerance_m)
      .unit("m")
      .non_negative()
      .doc("a neighbour on the line through a cluster's ends (within this): a piece of a surface");
  t.param("tracking.tracker.accel_sigma_mps2", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::accel_sigma_mps2)
      .unit("m/s²")
      .positive()
      .doc("Kalman filter: white-acceleration noise (1 σ)");
  t.param("tracking.tracker.range_sigma_m", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::range_sigma_m)
      .unit("m")
      .positive()
      .doc("measurement noise along the beam (1 σ)");
  t.param("tracking.tracker.cross_beam_factor", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::cross_beam_factor)
      .non_negative()
      .doc("across the beam: at least this × the arc between beams");
  t.param("tracking.tracker.initial_speed_sigma_mps", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::initial_speed_sigma_mps)
      .unit("m/s")
      .positive()
      .doc("a new track's velocity uncertainty (1 σ)");
  t.param("tracking.tracker.gate_chi2", &P::tracking, &TrackingParams::tracker, &TrackerParams::gate_chi2)
      .positive()
      .doc("association gate, squared Mahalanobis distance (2 dof)");
  t.param("tracking.tracker.gate_max_m", &P::tracking, &TrackingParams::tracker, &TrackerParams::gate_max_m)
      .unit("m")
      .positive()
      .doc("association gate, Euclidean cap on the innovation");
  t.param("tracking.tracker.confirm_hits", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::confirm_hits)
      .at_least(1)
      .doc("hits that confirm a tentative track");
  t.param("tracking.tracker.max_visible_misses", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::max_visible_misses)
      .at_least(1)
      .doc("misses where the ring could have seen it that delete a track");
  t.param("tracking.tracker.max_coast_s", &P::tracking, &TrackingParams::tracker, &TrackerParams::max_coast_s)
      .unit("s")
      .non_negative()
      .doc("a hidden confirmed track is predicted on for at most this long");
  t.param("tracking.tracker.tentative_coast_s", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::tentative_coast_s)
      .unit("s")
      .non_negative()
      .doc("the same for a tentative track");
  t.param("tracking.tracker.body_radius_m", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::body_radius_m)
      .unit("m")
      .positive()
      .doc("a beam this near a track's prediction could have seen it");
  t.param("tracking.tracker.moving_speed_mps", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::moving_speed_mps)
      .unit("m/s")
      .non_negative()
      .doc("moving: speed above this ...");
  t.param("tracking.tracker.moving_sigmas", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::moving_sigmas)
      .non_negative()
      .doc("... and above this × its own standard deviation ...");
  t.param("tracking.tracker.moving_displacement_m", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::moving_displacement_m)
      .unit("m")
      .non_negative()
      .doc("... and displaced from its birth by this + a bound on its size");
  t.param("tracking.tracker.free_space_radius_m", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::free_space_radius_m)
      .unit("m")
      .non_negative()
      .doc("free-space evidence: a beam this near the reference return ...");
  t.param("tracking.tracker.free_space_margin_m", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::free_space_margin_m)
      .unit("m")
      .non_negative()
      .doc("... sees beyond it by this (or the body comes this much nearer on its ray)");
  t.param("tracking.tracker.free_space_view", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::free_space_view)
      .unit("rad")
      .non_negative()
      .doc("the reference return is renewed when the ring moved more than this × its range");
  t.param("tracking.tracker.approach_hits", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::approach_hits)
      .at_least(1)
      .doc("the approach cue: hits a track needs before its closing speed counts ...");
  t.param("tracking.tracker.approach_max_hits", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::approach_max_hits)
      .at_least(1)
      .doc("... and at most (more: a body at rest the ring has long seen)");
  t.param("tracking.tracker.approach_mean_speed_mps", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::approach_mean_speed_mps)
      .unit("m/s")
      .non_negative()
      .doc(
          "... its measured centroid must have come toward the robot this fast since its birth (a jamb's "
          "sliding return has not; 0: not checked) ...");
  t.param("tracking.tracker.approach_speed_mps", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::approach_speed_mps)
      .unit("m/s")
      .non_negative()
      .doc("... the speed toward the robot it must exceed ...");
  t.param("tracking.tracker.approach_sigmas", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::approach_sigmas)
      .non_negative()
      .doc("... and that many standard deviations of it");
  t.param("tracking.tracker.approach_range_m", &P::tracking, &TrackingParams::tracker,
          &TrackerParams::approach_range_m)
      .unit("m")
      .non_negative()
      .doc("the approach cue looks this far (clearance from the ring)");
  t.param("tracking.tracker.horizon_s", &P::tracking, &TrackingParams::tracker, &TrackerParams::horizon_s)
      .unit("s")
      .positive()
      .doc("predicted clearance and time to collision are looked for this far ahead");
  t.param("tracking.tracker.max_tracks", &P::tracking, &TrackingParams::tracker, &TrackerParams::max_tracks)
      .at_least(1)
      .doc("tracks alive at most");

  // --- rules across fields
  t.check("escape.wall_distance_m", [](const P& p) {
    return p.escape.wall_distance_m < p.escape.pass_clearance_m ? "must be at least escape.pass_clearance_m"
                                                                : "";
  });
  t.check("escape.follow_radius_m", [](const P& p) {
    return p.escape.follow_radius_m <= p.escape.wall_distance_m ? "must exceed escape.wall_distance_m" : "";
  });
  t.check("escape.plan.window_m", [](const P& p) {
    const double cells = p.escape.plan.window_m / p.escape.plan.resolution_m;
    return cells < 8.0 || cells > 4096.0 ? "must be 8 to 4096 cells of escape.plan.resolution_m" : "";
  });
  t.check("behaviors.seek", [](const P& p) { return name_a_behaviour(p.seek_behavior); });
  t.check("behaviors.escape", [](const P& p) { return name_a_behaviour(p.escape.behavior); });
  return t;
}

using File = config::ParamFile<NavigatorParams, ParamError, make_table>;

}  // namespace

std::vector<config::ParamInfo> param_list() {
  return File::list();
}

std::vector<config::ParamInfo> param_values(const NavigatorParams& values) {
  return File::table().list(values);
}

std::string_view to_string(SpeedMode mode) noexcept {
  return mode == SpeedMode::kFuzzy ? "steering_velocity" : "steering_only";
}

std::optional<SpeedMode> parse_speed_mode(std::string_view text) noexcept {
  if (text == "steering_velocity" || text == "fuzzy") return SpeedMode::kFuzzy;
  if (text == "steering_only" || text == "constant") return SpeedMode::kConstant;
  return std::nullopt;
}

NavigatorParams parse_params(std::string_view text, const std::string& name,
                             const std::filesystem::path& base_dir) {
  return File::parse(text, name, base_dir);
}

void validate(const NavigatorParams& p) {
  File::validate(p, p.source.empty() ? std::string("<params>") : p.source);
}

void apply_escape_option(NavigatorParams& params, std::string_view value) {
  if (value.empty()) throw ParamError("<command line>", 0, "--escape", "expected on, off or a behaviour id");
  if (value == "on" || value == "off") {
    params.escape.enabled = value == "on";
    return;
  }
  params.escape.enabled = true;
  params.escape.behavior = std::string(value);
}

NavigatorParams load_params(const std::filesystem::path& path) {
  return File::load(path);
}

}  // namespace fzm::navigator
