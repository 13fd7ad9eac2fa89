#pragma once
/// @file
/// The navigator's parameters: one struct, defaults here, validated when
/// loaded from its YAML file (config/navigator.yaml; every field declared
/// once in src/params.cpp, listed by param_list()).
/// The core receives an immutable copy.

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "fzm/config/error.hpp"
#include "fzm/config/listing.hpp"
#include "fzm/navigator/tracker.hpp"

namespace fzm::navigator {

/// A parameter file that cannot be used. what() is "file:line: field: problem"
/// (line omitted when unknown).
class ParamError : public config::ConfigError {
 public:
  using ConfigError::ConfigError;
};

enum class AngleUnit { kRadians, kDegrees };

/// What the velocity controller's output means.
enum class SpeedChangeUnit {
  kPerSecond,  ///< an acceleration (m/s^2): delta_v = output * dt
  kPerStep,    ///< a change of speed for this step (m/s)
};

/// How the steering controller file's inputs and output map onto the
/// navigator's quantities (names as the controller file declares them).
struct SteeringBinding {
  std::filesystem::path file;  ///< absolute once loaded (relative paths resolve from the parameter file)
  std::string distance_input = "distance";              ///< d_j, metres
  std::string goal_angle_input = "goal_angle";          ///< theta_j = alpha_j - beta_j
  std::string obstacle_angle_input = "obstacle_angle";  ///< gamma_j
  std::string output = "steering";                      ///< delta_theta_j, CCW positive
  AngleUnit angle_unit = AngleUnit::kRadians;           ///< of theta, gamma and delta_theta in the file
};

struct VelocityBinding {
  std::filesystem::path file;
  std::string distance_input = "obstacle_distance";   ///< d_j, metres
  std::string goal_distance_input = "goal_distance";  ///< d_gj, metres
  std::string output = "acceleration";                ///< delta_v_j
  SpeedChangeUnit output_unit = SpeedChangeUnit::kPerSecond;
  double output_scale = 1.0;  ///< multiplies the output (after the unit conversion)
  /// Full width of the frontal sector whose nearest obstacle feeds the
  /// velocity controller's d_j (docs/navigator.md, "choices"); 360 = the
  /// whole scan cylinder, as the chapter.
  double obstacle_sector_deg = 180.0;
};

enum class SpeedMode {
  kFuzzy,     ///< steering + velocity controllers (Fig. 9 (b))
  kConstant,  ///< steering only, constant cruise speed (Fig. 9 (a))
};

/// Turn commitment (docs/navigator.md, "choices"): while an obstacle blocks
/// the way ahead, keep turning the way the steering controller first chose.
/// A rule base that passes an obstacle on the goal's side changes its mind
/// across the goal-angle sets' boundary (close_right -> left, forward ->
/// right); in discrete steps at the robot's turn-rate limit that boundary
/// makes the robot dither in front of the obstacle.
struct CommitParams {
  bool enabled = true;
  double distance_m = 1.2;                 ///< an obstacle this close ...
  double sector_rad = 1.5707963267948966;  ///< ... within this frontal sector (full width) blocks
  double min_turn_rad = 0.05;              ///< a decision is a turn at least this large
  double halted_speed_mps = 0.02;          ///< below this speed any close obstacle blocks
};

struct StuckParams {
  double window_s = 8.0;         ///< no progress for this long (simulated time) -> stuck
  double min_progress_m = 0.25;  ///< progress = best distance to goal improving by this much
  /// Halted (speed below halted_speed_mps) for this long short of the goal ->
  /// stuck at once, without waiting for the window; 0: off.
  double halted_s = 0.0;
  double halted_speed_mps = 0.02;
};

/// The "plan" escape (planned_escape.hpp): a short-term map of the ring's
/// returns, searched for a way to the goal.
struct PlanParams {
  double resolution_m = 0.05;        ///< map cell edge
  double window_m = 16.0;            ///< edge of the square map window that rolls with the robot
  double max_range_m = 3.0;          ///< readings beyond this are not mapped (beams traced this far)
  double inscribed_margin_m = 0.07;  ///< cells nearer an obstacle than footprint + this cannot hold the robot
  double inflation_m = 0.4;          ///< paths pay extra within this beyond the inscribed radius
  double cost_weight = 4.0;          ///< the extra cost factor at the inscribed radius
  double replan_s = 0.5;             ///< the path is searched again this often (and when it is blocked)
  double carrot_m = 0.3;             ///< the robot steers at the path point this far ahead
  /// Leave (back to seeking) when closer to the goal than where the escape
  /// began by leave_margin_m and the map's straight line to the goal keeps
  /// this much more than the inscribed radius from every known obstacle.
  double leave_clearance_m = 0.2;
  /// Search on a worker thread, off the control path: the step that asks
  /// for a search goes on with the path it has (or brakes, when the escape
  /// has just begun), and the next step takes the new one up — waited for
  /// under a lockstep clock, so that runs repeat; never waited for under a
  /// live clock (StepInput::realtime), where it is taken up once ready.
  /// false (shipped): the search runs inside the step that asks for it and
  /// the path is used at once (the incremental distance field keeps it to
  /// the A* search's cost). Off by default because the one-step delay
  /// changes trajectories: docs/navigator.md, the `plan` escape.
  bool background = false;
};

/// Escape by boundary following (behavior.hpp, WallFollow) or by planning
/// on a short-term map (planned_escape.hpp, PlannedEscape).
struct EscapeParams {
  bool enabled = false;
  std::string behavior = "wall_follow";  ///< registry id (behavior.hpp)
  /// +1 keep the obstacle on the left, -1 on the right, 0 (auto) the side
  /// the free space towards the goal says; the other side after a give-up.
  int side = 0;
  /// A direction is passable when the footprint grown by this is free
  /// (free_run); gaps narrower than the footprint's diameter + twice this
  /// count as boundary.
  double pass_clearance_m = 0.1;
  double wall_distance_m = 0.4;  ///< clearance kept from the followed boundary where there is room
  double speed_mps = 0.25;
  double look_ahead_m = 0.5;     ///< a direction is followed when it is free for this far
  double follow_radius_m = 1.5;  ///< the boundary is searched within this clearance; leave look-ahead
  double leave_margin_m = 0.3;   ///< leave when closer to the goal than where it got stuck by this much
  /// Back within this of where the escape began after 2 m of travel: the
  /// boundary was followed all round; follow the other side.
  double loop_radius_m = 0.4;
  /// Stuck within this of where one of the last 8 escapes for the same goal
  /// began: follow the other side than that one did; 0: off.
  double hit_memory_m = 0.0;
  double max_duration_s = 90.0;  ///< give up (state stuck) after this long
  /// ... or when it has not got stall_distance_m away from where it was
  /// stall_s ago (turning in a pocket); 0: off.
  double stall_s = 0.0;
  double stall_distance_m = 0.5;
  PlanParams plan;
};

/// Moving obstacles (issue 19, docs/navigator.md "Tracking moving
/// obstacles"): the tracker run every step, movers' trails cleared from the
/// `plan` escape's map, the velocity controller fed the nearest mover's
/// predicted clearance, and a yield manoeuvre. Off: none of it runs and the
/// navigator is the one without tracking, command for command.
struct TrackingParams {
  bool enabled = false;
  /// The tracker's own parameters; ring_radius_m is footprint_radius_m.
  TrackerParams tracker;
  /// Velocity: the nearest mover whose predicted clearance (over
  /// tracker.horizon_s) is smaller than the front's present one, and whose
  /// closest approach lies ahead (within +-90 deg of the heading), feeds its
  /// predicted clearance as the velocity controller's d.
  bool predicted_distance = true;
  /// Yield: a mover's time to collision at most this ...
  double yield_ttc_s = 3.0;
  /// ... while the robot is slower than this: move aside, across the
  /// mover's path, away from it. 0: no yield.
  double yield_below_speed_mps = 0.2;
  double yield_speed_mps = 0.5;  ///< forward speed of the move aside
  /// > 0: back off at up to this speed when the aside direction is behind
  /// (the one exception to speed in [0, max]); 0: never reverse.
  double yield_reverse_mps = 0.0;
  /// Map: cells within this of a moving track's trail (its last
  /// clear_trail_s of motion) and farther than this from where it is now
  /// are forgotten (made unknown) each step.
  double clear_radius_m = 0.6;
  double clear_trail_s = 1.0;
  /// The approach cue (Tracker::nearest_approaching): a body closing on
  /// the robot before its track is classified moving counts in the guard
  /// as a mover does (the robot's speed toward it one it can shed before
  /// they meet). Held this long after it was last seen, carried on at its
  /// velocity (a one-scan miss does not lift the cap).
  bool approach_cue = false;
  double approach_hold_s = 0.25;
};

/// The guard (docs/navigator.md, "The guard"): Nav2's collision monitor in
/// its "approach" mode, after every behaviour — the commanded speed is
/// capped so that braking at brake_mps2 stops the footprint (grown by
/// margin_m) stop_margin_m short of the first return along the new
/// direction of travel. Off: the commands are the behaviours', untouched.
struct GuardParams {
  bool enabled = false;
  double margin_m = 0.03;       ///< the footprint grown by this must not touch a return
  double brake_mps2 = 0.5;      ///< deceleration the cap assumes (below the robot's own limit)
  double stop_margin_m = 0.05;  ///< stop this short
  double look_m = 3.0;          ///< returns farther along than this do not cap
  /// Neighbouring returns closer together than this are joined (free_run):
  /// the footprint's diameter, so that a thin gap between two beams' returns
  /// does not read as free.
  double join_m = 0.7;
  /// Returns seen during the last memory_s count too (where they were seen,
  /// in the world): what the ring has seen counts between its beams. 0:
  /// this step's returns only.
  double memory_s = 1.0;
  /// Whatever is ahead may itself come closer at this speed (a walker that
  /// does not see the robot): the cap is the one that sheds the robot's
  /// speed before they meet (as for a tracked mover). 0: what is ahead
  /// stands still.
  double ahead_closing_mps = 0.0;
  /// A return whose range along its beam shrank between the last two scans
  /// faster than the robot's own displacement explains, by more than this,
  /// is taken to close by itself at the speed measured: wherever it is (not
  /// only ahead), the robot's speed toward it is capped so that it is shed
  /// before they meet. A walker coming from the side beside a wall or a box
  /// is not a track candidate (it does not stand out against its
  /// background) and is outside the corridor ahead until it is in reach.
  /// 0: off.
  double measured_closing_min_mps = 0.0;
  /// A closing faster than this is another surface that came into the beam
  /// (an edge) or the ring's sampling of a surface, not a walker. A
  /// closing counts only when the last scan measured one too, along a
  /// neighbouring direction.
  double measured_closing_max_mps = 1.5;
  /// Within this clearance, a tracked mover or a return closing by itself
  /// (measured_closing_min_mps) is not turned toward while the robot moves:
  /// a behaviour's turn that would bring the direction of travel nearer to
  /// it is withheld. 0: off.
  double closing_turn_m = 0.0;
  /// A body may lie between the ring's beams, unseen, until its clearance
  /// is this small (a triangle's tip or a thin post between 16 beams): the
  /// speed is never more than braking at brake_mps2 sheds within it,
  /// sqrt(2 brake_mps2 unseen_clearance_m), wherever the ring reads free.
  /// 0: off (only what the ring has seen caps the speed).
  double unseen_clearance_m = 0.0;
};

struct NavigatorParams {
  std::string source;  ///< the file it came from ("<defaults>" otherwise)
  SteeringBinding steering;
  VelocityBinding velocity;
  std::string seek_behavior = "fuzzy";
  SpeedMode speed_mode = SpeedMode::kFuzzy;
  double constant_speed_mps = 0.3;  ///< kConstant: cruise speed (capped by the goal's max speed)
  /// Added to the measured clearance before it is fed to the controllers as
  /// d_j: 0 feeds the clearance from the platform's surface; the footprint
  /// radius would feed the distance from the robot's centre.
  double distance_offset_m = 0.0;
  double scan_radius_m = 1.5;  ///< radius of the scan cylinder (clearance from the sensor ring)
  /// Radius of the sensor ring around the robot's centre, the footprint's
  /// radius (readings are clearances from it). Used by the escape's
  /// free-space checks.
  double footprint_radius_m = 0.35;
  /// d_j fed when nothing is inside the scan cylinder; unset: the upper end
  /// of the controllers' distance universe ("far").
  std::optional<double> no_obstacle_distance_m;
  double no_obstacle_angle_rad = 1.5707963267948966;  ///< gamma fed then ("far_left", as Table 2)
  double arrival_tolerance_m = 0.2;                   ///< when the goal's own tolerance is <= 0
  double default_max_speed_mps = 0.5;                 ///< when the goal's max speed is <= 0
  double creep_speed_mps =
      0.05;  ///< kFuzzy: floor on speed while the goal is not reached and the front is free
  double creep_clearance_m = 0.3;      ///< front clearance needed to creep
  double max_delta_heading_rad = 0.5;  ///< per step, before the robot's own limits
  double max_delta_speed_mps = 0.1;    ///< per step, before the robot's own limits
  double default_dt_s = 0.05;          ///< step length until the clock tells
  double input_deadline_s = 0.5;       ///< wall clock: a step's inputs must complete within this
  double command_valid_for_s = 0.5;    ///< DriveCommand.valid_for_s
  CommitParams commit;
  StuckParams stuck;
  EscapeParams escape;
  TrackingParams tracking;
  GuardParams guard;
};

/// Reads and validates a parameter file. Throws ParamError.
NavigatorParams load_params(const std::filesystem::path& path);
/// `text` parsed as if it were the file `name`; relative controller paths
/// resolve from `base_dir`.
NavigatorParams parse_params(std::string_view text, const std::string& name,
                             const std::filesystem::path& base_dir);
/// Checks ranges and consistency; throws ParamError naming the field.
void validate(const NavigatorParams& params);
/// Every field of the file: key, unit, range, default, meaning (the table in
/// docs/navigator.md and `fzm-navigator --list-params`).
std::vector<config::ParamInfo> param_list();
/// The same rows with `values`' fields in place of the defaults
/// (ParamInfo::fallback, as the file would write them): what two
/// configurations differ in, key by key.
std::vector<config::ParamInfo> param_values(const NavigatorParams& values);

/// A program's --escape option: "on" or "off" set escape.enabled; any other
/// value names the escape behaviour (behaviors.escape, e.g. "plan" or
/// "wall_follow") and turns the escape on — an unknown id fails where the
/// navigator is built. Throws ParamError (field "--escape") when empty.
void apply_escape_option(NavigatorParams& params, std::string_view value);
/// The help text of that option, for every program that has it.
inline constexpr const char* kEscapeOptionHelp =
    "on, off, or the escape behaviour to use (plan, wall_follow): overrides escape.enabled and "
    "behaviors.escape";

std::string_view to_string(SpeedMode mode) noexcept;
/// "fuzzy"/"steering_velocity" or "constant"/"steering_only"; nullopt otherwise.
std::optional<SpeedMode> parse_speed_mode(std::string_view text) noexcept;

}  // namespace fzm::navigator
