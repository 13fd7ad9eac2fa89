// fzm-planner's parameter file, declared once (config::ParamTable): the
// reading, the ranges, --list-params and docs/planner.md's table. The ranges
// are ExecutionParams::validate()'s and plan_subgoals()'s, so a file that
// loads also starts.
#include "fzm/planner/params.hpp"

#include "fzm/config/params.hpp"

namespace fzm::planner {
namespace {

using Table = config::ParamTable<PlannerParams, ParamError>;
using P = PlannerParams;
using E = ExecutionParams;
using F = PotentialFieldParams;

Table make_table() {
  Table t;
  t.param("via_tolerance_m", &P::execution, &E::via_tolerance_m)
      .unit("m")
      .positive()
      .doc("a via point (sub-goal, step end) counts as passed this close");
  t.param("goal_tolerance_m", &P::execution, &E::final_tolerance_m)
      .unit("m")
      .positive()
      .doc("the mission's goal counts as reached this close");
  t.param("max_speed_mps", &P::execution, &E::max_speed_mps)
      .unit("m/s")
      .positive()
      .doc("local goals' speed limit inside sectors");
  t.param("door_speed_mps", &P::execution, &E::door_speed_mps)
      .unit("m/s")
      .positive()
      .doc("... on get-close-to and cross steps");
  t.param("blocked_radius_m", &P::execution, &E::blocked_radius_m)
      .unit("m")
      .positive()
      .doc("the navigator stuck this close to the next door: that door is blocked");
  t.param("max_retries", &P::execution, &E::max_retries)
      .non_negative()
      .doc("stuck elsewhere: skip a via point or re-plan, this often per step");
  t.param("door_tolerance_m", &P::execution, &E::door_tolerance_m)
      .unit("m")
      .positive()
      .doc("get-close-to a door: this close (lined up before crossing)");
  t.param("door_retries", &P::execution, &E::door_retries)
      .non_negative()
      .doc("stuck before a door: approach it again this often before it counts as blocked");
  t.param("opening_approach_m", &P::execution, &E::opening_approach_m)
      .unit("m")
      .positive()
      .doc("a step ending at an opening lines up this far in front of it");
  t.param("obstacle_dwell_s", &P::execution, &E::obstacle_dwell_s)
      .unit("s")
      .positive()
      .doc("a tracked obstacle standing in the next door this long (simulated time) blocks it");
  t.param("obstacle_clear_s", &P::execution, &E::obstacle_clear_s)
      .unit("s")
      .positive()
      .doc("waiting before such a door: held once a track stood in it this long, gone on once none has");
  t.param("obstacle_speed_mps", &P::execution, &E::obstacle_speed_mps)
      .unit("m/s")
      .positive()
      .doc("standing: a track not flagged moving and slower than this");
  t.param("obstacle_depth_m", &P::execution, &E::obstacle_depth_m)
      .unit("m")
      .positive()
      .doc("in the door: a track within this of the door's line, on either side");
  t.param("obstacle_radius_m", &P::execution, &E::obstacle_radius_m)
      .unit("m")
      .non_negative()
      .doc("a track's body spans at least this about its position (or half its size)");
  t.param("passage_margin_m", &P::execution, &E::passage_margin_m)
      .unit("m")
      .non_negative()
      .doc("the door is obstructed when less than 2 x robot radius + this of its width is free");
  t.param("max_replans", &P::max_replans).doc("replans per mission before it fails");
  t.param("arrival_tolerance_m", &P::arrival_tolerance_m)
      .unit("m")
      .positive()
      .doc("arrived only with the robot's own pose this close to the goal (topological level)");
  t.param("sim_silence_s", &P::sim_silence_s)
      .unit("s")
      .positive()
      .doc("no clock or state from fzm-sim this long (wall clock): missions paused");
  t.param("sim_exit_after_s", &P::sim_exit_after_s)
      .unit("s")
      .positive()
      .doc("... this long (at least sim_silence_s): --exit-on-clock-end exits with status 3");
  t.param("potential_field.attraction", &P::execution, &E::field, &F::attraction)
      .positive()
      .doc("gain of the (unit, conic) attraction");
  t.param("potential_field.repulsion", &P::execution, &E::field, &F::repulsion)
      .non_negative()
      .doc("gain of the repulsion k (1/d − 1/d0) / d²");
  t.param("potential_field.influence_m", &P::execution, &E::field, &F::influence_m)
      .unit("m")
      .positive()
      .doc("d0: obstacles farther than this do not repel");
  t.param("potential_field.robot_radius_m", &P::execution, &E::field, &F::robot_radius_m)
      .unit("m")
      .non_negative()
      .doc("distances are measured from the robot's rim");
  t.param("potential_field.step_m", &P::execution, &E::field, &F::step_m)
      .unit("m")
      .positive()
      .doc("descent step");
  t.param("potential_field.subgoal_spacing_m", &P::execution, &E::field, &F::subgoal_spacing_m)
      .unit("m")
      .positive()
      .doc("path length between sub-goals");
  t.param("potential_field.goal_tolerance_m", &P::execution, &E::field, &F::goal_tolerance_m)
      .unit("m")
      .positive()
      .doc("the descent has reached its target this close");
  t.param("potential_field.stall_steps", &P::execution, &E::field, &F::stall_steps)
      .at_least(1)
      .doc("a local minimum: no progress over this many steps ...");
  t.param("potential_field.stall_progress_m", &P::execution, &E::field, &F::stall_progress_m)
      .unit("m")
      .positive()
      .doc("... of at least this much towards the target");
  t.param("potential_field.grid_m", &P::execution, &E::field, &F::grid_m)
      .unit("m")
      .positive()
      .doc("wavefront grid resolution");
  t.param("potential_field.max_steps", &P::execution, &E::field, &F::max_steps)
      .at_least(1)
      .doc("descent steps before it gives up");
  return t;
}

using File = config::ParamFile<PlannerParams, ParamError, make_table>;

}  // namespace

std::vector<config::ParamInfo> param_list() {
  return File::list();
}

PlannerParams parse_params(std::string_view text, const std::string& name) {
  return File::parse(text, name, std::filesystem::path(name).parent_path());
}

PlannerParams load_params(const std::filesystem::path& path) {
  return File::load(path);
}

}  // namespace fzm::planner
