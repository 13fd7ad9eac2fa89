#include "fzm/navigator/controllers.hpp"

#include <span>
#include <string>

#include "fzm/fuzzy/io.hpp"
#include "fzm/navigator/conventions.hpp"

namespace fzm::navigator {

namespace {

std::size_t input_index(const fuzzy::Model& m, const std::string& name, const std::string& file,
                        const char* field) {
  const std::size_t i = fuzzy::find_input(m, name);
  if (i == fuzzy::npos) {
    std::string have;
    for (const auto& v : m.inputs) have += (have.empty() ? "" : ", ") + v.name;
    throw ParamError(file, 0, field, "controller has no input '" + name + "' (it has: " + have + ")");
  }
  return i;
}

std::size_t output_index(const fuzzy::Model& m, const std::string& name, const std::string& file,
                         const char* field) {
  const std::size_t i = fuzzy::find_output(m, name);
  if (i == fuzzy::npos) {
    std::string have;
    for (const auto& v : m.outputs) have += (have.empty() ? "" : ", ") + v.name;
    throw ParamError(file, 0, field, "controller has no output '" + name + "' (it has: " + have + ")");
  }
  return i;
}

void check_counts(const fuzzy::Controller& c, std::size_t inputs, const std::string& file) {
  if (c.input_count() != inputs) {
    throw ParamError(file, 0, "inputs",
                     "expected " + std::to_string(inputs) + " inputs, the controller has " +
                         std::to_string(c.input_count()));
  }
  if (c.output_count() == 0 || c.output_count() > 4) {
    throw ParamError(file, 0, "outputs", "expected 1 to 4 outputs");
  }
}

}  // namespace

SteeringController::SteeringController(fuzzy::Controller controller, const SteeringBinding& b)
    : controller_(std::move(controller)) {
  const std::string file = b.file.string();
  check_counts(controller_, 3, file);
  const auto& m = controller_.model();
  i_distance_ = input_index(m, b.distance_input, file, "steering.inputs.distance");
  i_theta_ = input_index(m, b.goal_angle_input, file, "steering.inputs.goal_angle");
  i_gamma_ = input_index(m, b.obstacle_angle_input, file, "steering.inputs.obstacle_angle");
  if (i_distance_ == i_theta_ || i_distance_ == i_gamma_ || i_theta_ == i_gamma_) {
    throw ParamError(file, 0, "steering.inputs", "the three inputs must be different variables");
  }
  i_out_ = output_index(m, b.output, file, "steering.output");
  const bool deg = b.angle_unit == AngleUnit::kDegrees;
  angle_to_file_ = deg ? geometry::rad2deg(1.0) : 1.0;
  file_to_rad_ = deg ? geometry::deg2rad(1.0) : 1.0;
  distance_far_m_ = m.inputs[i_distance_].max;
}

double SteeringController::delta_heading(double distance_m, double theta_rad, double gamma_rad) noexcept {
  in_[i_distance_] = distance_m;
  in_[i_theta_] = theta_rad * angle_to_file_;
  in_[i_gamma_] = gamma_rad * angle_to_file_;
  controller_.evaluate(std::span<const double>(in_),
                       std::span<double>(out_.data(), controller_.output_count()));
  return out_[i_out_] * file_to_rad_;
}

VelocityController::VelocityController(fuzzy::Controller controller, const VelocityBinding& b)
    : controller_(std::move(controller)) {
  const std::string file = b.file.string();
  check_counts(controller_, 2, file);
  const auto& m = controller_.model();
  i_distance_ = input_index(m, b.distance_input, file, "velocity.inputs.distance");
  i_goal_ = input_index(m, b.goal_distance_input, file, "velocity.inputs.goal_distance");
  if (i_distance_ == i_goal_) throw ParamError(file, 0, "velocity.inputs", "the two inputs must differ");
  i_out_ = output_index(m, b.output, file, "velocity.output");
  scale_ = b.output_scale;
  per_second_ = b.output_unit == SpeedChangeUnit::kPerSecond;
  distance_far_m_ = m.inputs[i_distance_].max;
}

double VelocityController::delta_speed(double distance_m, double goal_distance_m, double dt_s) noexcept {
  in_[i_distance_] = distance_m;
  in_[i_goal_] = goal_distance_m;
  controller_.evaluate(std::span<const double>(in_),
                       std::span<double>(out_.data(), controller_.output_count()));
  return out_[i_out_] * scale_ * (per_second_ ? dt_s : 1.0);
}

ControllerSet load_controllers(const NavigatorParams& params) {
  auto load = [](const std::filesystem::path& path) {
    try {
      return fuzzy::load_controller(path);
    } catch (const fuzzy::LoadError& e) {
      // The controller file's own place and field, not the parameter file's.
      throw ParamError(e.file(), e.line(), e.column(), e.field(), e.problem());
    }
  };
  return ControllerSet{SteeringController(load(params.steering.file), params.steering),
                       VelocityController(load(params.velocity.file), params.velocity)};
}

}  // namespace fzm::navigator
