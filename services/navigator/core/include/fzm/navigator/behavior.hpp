#pragma once
/// @file
/// Behaviours: a small strategy interface in the manner of nav2_core's
/// controller plugins and Brooks' layered modules. The navigator runs one
/// "seek" behaviour (the chapter's fuzzy controllers) and, when the escape
/// switch is on and the robot is stuck, an "escape" behaviour on top of it
/// until that behaviour says control may go back. Implementations are
/// registered explicitly by id (no static self-registration, no dlopen: the
/// process is the unit users swap).

#include <array>
#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fzm/navigator/controllers.hpp"
#include "fzm/navigator/params.hpp"
#include "fzm/navigator/scan.hpp"
#include "fzm/navigator/tracker.hpp"

namespace fzm::navigator {

/// What a behaviour sees each step. Angles per conventions.hpp.
struct Perception {
  double time_s = 0.0;    ///< simulated time of the step
  double dt_s = 0.05;     ///< step length
  bool realtime = false;  ///< StepInput::realtime
  double x_m = 0.0, y_m = 0.0;
  double heading_rad = 0.0;  ///< alpha
  double speed_mps = 0.0;
  const ScanView* scan = nullptr;
  NearestObstacle nearest;        ///< inside the scan cylinder (steering's d, gamma)
  NearestObstacle nearest_front;  ///< inside the cylinder and the velocity sector (velocity's d)
  double goal_x_m = 0.0, goal_y_m = 0.0;
  double goal_distance_m = 0.0;  ///< d_g
  double theta_rad = 0.0;        ///< alpha - beta
  double max_speed_mps = 0.0;    ///< the goal's speed limit
  /// Tracking on (tracking.enabled): the tracker's tracks after this step's
  /// scan (empty otherwise) ...
  std::span<const Track> tracks{};
  /// ... and the nearest mover's smallest predicted clearance over the
  /// tracker's horizon when it is smaller than the front's present one and
  /// its closest approach lies ahead (+inf otherwise): the velocity
  /// controller's d in its place (tracking.predicted_distance).
  double predicted_front_m = std::numeric_limits<double>::infinity();
};

/// A behaviour's command for one step, before the navigator's limits.
struct Motion {
  double delta_heading_rad = 0.0;
  double delta_speed_mps = 0.0;
};

class Behavior {
 public:
  virtual ~Behavior() = default;
  /// The registry id of the implementation ("fuzzy", "wall_follow").
  virtual std::string_view type() const noexcept = 0;
  /// Called every step while a goal is pursued, whichever behaviour is in
  /// control, before done() and compute(): a behaviour that remembers what
  /// the robot saw (a map) updates its memory here.
  virtual void observe(const Perception& /*p*/) noexcept {}
  /// Called when the behaviour takes control.
  virtual void activate(const Perception& /*p*/) noexcept {}
  /// Called when it loses control.
  virtual void deactivate() noexcept {}
  /// One step. Must not allocate or throw.
  virtual Motion compute(const Perception& p) noexcept = 0;
  /// For escape behaviours: true once goal seeking may resume.
  virtual bool done(const Perception& /*p*/) const noexcept { return false; }
  /// For escape behaviours: true when this activation cannot succeed (the
  /// navigator gives up on it as when it runs too long).
  virtual bool failed(const Perception& /*p*/) const noexcept { return false; }
  /// Called when the navigator gives up on this activation (it ran too long
  /// or failed());
  /// a behaviour may try another way next time.
  virtual void gave_up() noexcept {}
};

/// What a factory gets to build a behaviour.
struct BehaviorContext {
  const NavigatorParams& params;
  const ControllerSet& controllers;  ///< templates: copy them, one per behaviour instance
};

class BehaviorRegistry {
 public:
  using Factory = std::function<std::unique_ptr<Behavior>(const BehaviorContext&)>;

  /// Throws std::invalid_argument if `id` is already taken.
  void add(const std::string& id, Factory factory);
  template <class T>
  void add_type(const std::string& id) {
    add(id, [](const BehaviorContext& c) { return std::make_unique<T>(c); });
  }
  bool contains(const std::string& id) const { return factories_.count(id) > 0; }
  std::vector<std::string> ids() const;
  /// Throws ParamError (field `field` of the parameter file) for an unknown id.
  std::unique_ptr<Behavior> create(const std::string& id, const BehaviorContext& context,
                                   const std::string& field) const;

 private:
  std::map<std::string, Factory, std::less<>> factories_;
};

/// The chapter's navigator as a behaviour: steering controller for
/// delta_theta; velocity controller (SpeedMode::kFuzzy) or a constant cruise
/// speed (SpeedMode::kConstant) for delta_v. Id "fuzzy".
class FuzzySeek final : public Behavior {
 public:
  explicit FuzzySeek(const BehaviorContext& context);
  std::string_view type() const noexcept override { return "fuzzy"; }
  void activate(const Perception& p) noexcept override;
  Motion compute(const Perception& p) noexcept override;
  /// The committed turn direction (+1 CCW, -1 CW, 0 none).
  int committed() const noexcept { return committed_; }

 private:
  CommitParams commit_;
  int committed_ = 0;
  SteeringController steering_;
  VelocityController velocity_;
  SpeedMode mode_;
  double constant_speed_;
  double far_distance_steering_, far_distance_velocity_, far_angle_;
  double creep_speed_, creep_clearance_, offset_;
};

/// Boundary following (Brooks' wall following, with the leave rule of the
/// Bug family): keep the obstacle on one side and move along it — each step
/// the direction is the first one, swept from the boundary's bearing away
/// from it, in which the robot's footprint grown by wall_distance_m is free
/// for look_ahead_m (free_run() over the whole ring, neighbouring returns
/// joined). The side is the one the free space towards the goal says
/// (`side: auto`) or the configured one; after a give-up or a full loop
/// round the boundary, the other. Leave (done) when closer to the goal than
/// where the escape began by leave_margin_m and the goal's direction is free
/// (a Tangent-Bug/DistBug-like rule with the stuck point as the hit point).
/// Id "wall_follow".
class WallFollow final : public Behavior {
 public:
  explicit WallFollow(const BehaviorContext& context);
  std::string_view type() const noexcept override { return "wall_follow"; }
  void activate(const Perception& p) noexcept override;
  Motion compute(const Perception& p) noexcept override;
  bool done(const Perception& p) const noexcept override;
  /// No headway: not stall_distance_m from where it was stall_s ago.
  bool failed(const Perception& p) const noexcept override;
  /// Follows the other side next time.
  void gave_up() noexcept override { flip_next_ = true; }

  /// +1: boundary on the left, -1: on the right.
  int side() const noexcept { return side_; }
  double hit_distance_m() const noexcept { return hit_distance_; }

  /// The side `auto` picks: the free direction (for the footprint grown by
  /// wall_distance_m, look_ahead_m far) nearest to the goal's bearing; going
  /// round to its left keeps the obstacle on the right (-1), and vice versa.
  /// +1 when no direction is free.
  int side_towards_free_space(const Perception& p) const noexcept;

 private:
  EscapeParams params_;
  FreeRunGeometry follow_, comfort_, leave_;
  int side_;
  bool flip_next_ = false;
  int turn_sign_ = 0;  // turning in place: the committed direction
  double hit_distance_ = 0.0;
  struct Hit {
    double x = 0.0, y = 0.0, goal_x = 0.0, goal_y = 0.0;
    int side = 0;  // 0: unused
  };
  std::array<Hit, 8> hits_{};  // where the last escapes began, and their sides
  std::size_t hit_next_ = 0;
  double stall_x_ = 0.0, stall_y_ = 0.0, stall_t_ = 0.0;
  double start_x_ = 0.0, start_y_ = 0.0, last_x_ = 0.0, last_y_ = 0.0, travelled_ = 0.0;
};

/// Motion towards `direction_rad` (robot frame) for the escape behaviours.
/// Turns beyond 60 deg are made (nearly) in place and keep their direction
/// until aligned, `turn_sign` carrying it from step to step (the bearing of
/// what the robot steers by jumps between beams as it turns; turning in place
/// is safe for a disc). Speed v_max * cos(turn), none beyond 90 deg, capped
/// so that the robot can stop (at 0.4 m/s^2) `stop_margin_m` before what
/// `body` would touch straight ahead (free_run).
Motion drive_towards(double direction_rad, double v_max, const Perception& p, const FreeRunGeometry& body,
                     double stop_margin_m, int& turn_sign) noexcept;

/// The registry with the shipped behaviours: "fuzzy", "wall_follow" and
/// "plan" (planned_escape.hpp).
BehaviorRegistry default_registry();

}  // namespace fzm::navigator
