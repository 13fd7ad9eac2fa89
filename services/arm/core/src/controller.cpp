#include "fzm/arm/controller.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>

#include "fzm/fuzzy/io.hpp"

namespace fzm::arm {

LinkUnit::LinkUnit(fuzzy::Controller controller, std::size_t link, std::size_t links, std::string source)
    : controller_(std::move(controller)), link_(link), distances_(links - link), source_(std::move(source)) {
  if (link >= links) throw std::invalid_argument(source_ + ": link index out of range");
  const fuzzy::Model& model = controller_.model();
  const auto name_list = [&] {
    std::string names = "delta_theta, distance";
    for (std::size_t k = link + 2; k <= links; ++k) names += ", distal_distance_" + std::to_string(k);
    return names;
  };
  const std::string for_link =
      "the unit of link " + std::to_string(link + 1) + " of a " + std::to_string(links) + "-link arm";
  if (controller_.input_count() != 1 + distances_) {
    throw std::invalid_argument(source_ + ": " + for_link + " takes " + std::to_string(1 + distances_) +
                                " inputs (" + name_list() + "), the file has " +
                                std::to_string(controller_.input_count()));
  }
  if (controller_.output_count() != 1) {
    throw std::invalid_argument(source_ + ": a link unit has one output (tau), the file has " +
                                std::to_string(controller_.output_count()));
  }
  const auto find = [&](const std::string& name) {
    const std::size_t i = fuzzy::find_input(model, name);
    if (i == fuzzy::npos) {
      throw std::invalid_argument(source_ + ": " + for_link + " needs an input named '" + name +
                                  "' (inputs: " + name_list() + ")");
    }
    return i;
  };
  delta_index_ = find("delta_theta");
  distance_index_.push_back(find("distance"));
  for (std::size_t k = link + 2; k <= links; ++k)
    distance_index_.push_back(find("distal_distance_" + std::to_string(k)));
  for (const std::size_t i : distance_index_) {
    const auto& in = model.inputs[i];
    if (!(in.min < 0.0 && in.max > 0.0)) {
      throw std::invalid_argument(source_ + ": input '" + in.name +
                                  "' is a signed distance: its range must contain negative (left) and "
                                  "positive (right) values");
    }
    far_left_.push_back(in.min);
    far_right_.push_back(in.max);
  }
  inputs_.resize(1 + distances_);
}

double LinkUnit::far_value(std::size_t k, Side side) const noexcept {
  return side == Side::kLeft ? far_left_[k] : far_right_[k];
}

double LinkUnit::evaluate(double delta_theta_rad, std::span<const double> distances) {
  assert(distances.size() == distances_);
  inputs_[delta_index_] = delta_theta_rad;
  for (std::size_t k = 0; k < distances_; ++k) inputs_[distance_index_[k]] = distances[k];
  const double tau = controller_.evaluate(std::span<const double>(inputs_));
  // A controller whose default is NaN yields NaN when no rule fires: no
  // rule means no opinion, i.e. no motion from this pass.
  return std::isfinite(tau) ? tau : 0.0;
}

ArmController::ArmController(std::vector<LinkUnit> units, ControllerOptions options)
    : units_(std::move(units)), options_(options) {
  if (units_.empty()) throw std::invalid_argument("an arm needs at least one link unit");
  for (std::size_t j = 0; j < units_.size(); ++j) {
    if (units_[j].link() != j || units_[j].distance_inputs() != units_.size() - j) {
      throw std::invalid_argument(units_[j].source() + ": unit is not for link " + std::to_string(j + 1) +
                                  " of " + std::to_string(units_.size()));
    }
  }
  if (!std::isfinite(options_.propagation_range_m) || options_.propagation_range_m < 0.0) {
    throw std::invalid_argument("propagation_range_m must be >= 0");
  }
  if (!std::isfinite(options_.output_gain) || options_.output_gain <= 0.0) {
    throw std::invalid_argument("output_gain must be a positive number");
  }
  scratch_.resize(units_.size());
}

double ArmController::encoded_distance(std::size_t j, std::size_t k, Side side,
                                       const LinkSense& sense) const noexcept {
  const LinkUnit& unit = units_[j];
  const std::size_t i = k - j;
  if (k > j && !options_.propagation) return unit.far_value(i, side);
  const double range = k > j ? options_.propagation_range_m : 0.0;
  if (side == Side::kLeft) {
    if (range > 0.0 && sense.left_m < -range) return unit.far_value(i, side);
    return sense.left_detected ? std::min(sense.left_m, 0.0) : unit.far_value(i, side);
  }
  if (range > 0.0 && sense.right_m > range) return unit.far_value(i, side);
  return sense.right_detected ? std::max(sense.right_m, 0.0) : unit.far_value(i, side);
}

void ArmController::step(std::span<const double> delta_theta, std::span<const LinkSense> senses,
                         std::span<double> tau, std::span<UnitTrace> trace) {
  const std::size_t n = units_.size();
  assert(delta_theta.size() == n && senses.size() == n && tau.size() == n);
  assert(trace.empty() || trace.size() == n);
  for (std::size_t j = 0; j < n; ++j) {
    LinkUnit& unit = units_[j];
    const std::span<double> d(scratch_.data(), n - j);
    double pass[2];
    for (const Side side : {Side::kLeft, Side::kRight}) {
      for (std::size_t k = j; k < n; ++k) d[k - j] = encoded_distance(j, k, side, senses[k]);
      pass[side == Side::kLeft ? 0 : 1] = unit.evaluate(delta_theta[j], d);
    }
    const double t = std::clamp(options_.output_gain * (pass[0] + pass[1]), -1.0, 1.0);
    tau[j] = t;
    if (!trace.empty()) trace[j] = UnitTrace{pass[0], pass[1], t};
  }
}

std::vector<LinkUnit> load_units(const std::vector<std::filesystem::path>& files) {
  std::vector<LinkUnit> units;
  units.reserve(files.size());
  for (std::size_t j = 0; j < files.size(); ++j) {
    units.emplace_back(fuzzy::load_controller(files[j]), j, files.size(), files[j].string());
  }
  return units;
}

}  // namespace fzm::arm
