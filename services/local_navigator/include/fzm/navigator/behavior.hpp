#pragma once
/// @file
/// Behaviours: a small strategy interface in the manner of nav2_core's
/// controller plugins and Brooks' layered modules. The navigator runs one
/// "seek" behaviour (the chapter's fuzzy controllers) and, when the escape
/// switch is on and the robot is stuck, an "escape" behaviour on top of it
/// until that behaviour says control may go back. Implementations are
/// registered explicitly by id (no static self-registration, no dlopen: the
/// process is the unit users swap).

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "fzm/navigator/controllers.hpp"
#include "fzm/navigator/params.hpp"
#include "fzm/navigator/scan.hpp"

namespace fzm::navigator {

/// What a behaviour sees each step. Angles per conventions.hpp.
struct Perception {
  double time_s = 0.0;  ///< simulated time of the step
  double dt_s = 0.05;   ///< step length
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
  /// Called when the behaviour takes control.
  virtual void activate(const Perception& /*p*/) noexcept {}
  /// Called when it loses control.
  virtual void deactivate() noexcept {}
  /// One step. Must not allocate or throw.
  virtual Motion compute(const Perception& p) noexcept = 0;
  /// For escape behaviours: true once goal seeking may resume.
  virtual bool done(const Perception& /*p*/) const noexcept { return false; }
  /// Called when the navigator gives up on this activation (it ran too long);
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

/// Wall following (Brooks): keep the nearest obstacle abeam on one side at a
/// set clearance; leave when the robot is closer to the goal than where it
/// got stuck (by a margin) and the goal's direction is free (a Bug2-like
/// rule with the stuck point as the hit point). Id "wall_follow".
class WallFollow final : public Behavior {
 public:
  explicit WallFollow(const BehaviorContext& context);
  std::string_view type() const noexcept override { return "wall_follow"; }
  void activate(const Perception& p) noexcept override;
  Motion compute(const Perception& p) noexcept override;
  bool done(const Perception& p) const noexcept override;
  /// Follows the other side next time.
  void gave_up() noexcept override { side_ = -side_; }

  /// +1: wall on the left, -1: on the right.
  int side() const noexcept { return side_; }
  double hit_distance_m() const noexcept { return hit_distance_; }

 private:
  EscapeParams params_;
  int side_;
  double hit_distance_ = 0.0;
};

/// The registry with the shipped behaviours: "fuzzy" and "wall_follow".
BehaviorRegistry default_registry();

}  // namespace fzm::navigator
