#pragma once
/// @file
/// The chapter's two controllers, bound to the navigator's quantities: the
/// steering controller (d, theta, gamma) -> delta_theta (§4.2, Eqs. 9-11) and
/// the velocity controller (d, d_g) -> delta_v (Table 3, Eqs. 15-17). Inputs
/// are looked up by name in the controller files (params.hpp), so the files'
/// own input order does not matter; angle units are converted here.

#include <array>
#include <cstddef>

#include "fzm/fuzzy/controller.hpp"
#include "fzm/navigator/params.hpp"

namespace fzm::navigator {

class SteeringController {
 public:
  /// Throws ParamError (naming `binding.file`) when the controller does not
  /// have the named inputs and output.
  SteeringController(fuzzy::Controller controller, const SteeringBinding& binding);

  /// delta_theta in rad, CCW positive, for d (m), theta = alpha - beta (rad)
  /// and gamma (rad, CCW positive). NaN when no rule fires and the file gives
  /// no default. Allocation-free.
  double delta_heading(double distance_m, double theta_rad, double gamma_rad) noexcept;

  /// Upper end of the distance input's universe: what "far" is fed as.
  double distance_far_m() const noexcept { return distance_far_m_; }

 private:
  fuzzy::Controller controller_;
  std::size_t i_distance_, i_theta_, i_gamma_, i_out_;
  double angle_to_file_, file_to_rad_, distance_far_m_;
  std::array<double, 3> in_{};
  std::array<double, 4> out_{};
};

class VelocityController {
 public:
  VelocityController(fuzzy::Controller controller, const VelocityBinding& binding);

  /// delta_v in m/s (change of speed this step) for d (m) and d_g (m), with
  /// a step of dt_s (used when the file's output is an acceleration).
  double delta_speed(double distance_m, double goal_distance_m, double dt_s) noexcept;
  double distance_far_m() const noexcept { return distance_far_m_; }

 private:
  fuzzy::Controller controller_;
  std::size_t i_distance_, i_goal_, i_out_;
  double scale_, distance_far_m_;
  bool per_second_;
  std::array<double, 2> in_{};
  std::array<double, 4> out_{};
};

/// Both controllers as loaded from the parameter file's paths; copies share
/// the compiled rule bases and have their own scratch space (one per robot).
struct ControllerSet {
  SteeringController steering;
  VelocityController velocity;
};

/// Loads both files named by `params`. Throws ParamError naming the
/// controller file (with line and column from the fuzzy library's LoadError).
ControllerSet load_controllers(const NavigatorParams& params);

}  // namespace fzm::navigator
