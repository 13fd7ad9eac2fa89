#include "fzm/arm/controller.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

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

namespace {

// Danger of a distance term: close > near (left/right) > far; -1: unknown.
int danger(const std::string& term) {
  if (term == "close_left" || term == "close_right") return 2;
  if (term == "left" || term == "right") return 1;
  if (term == "far_left" || term == "far_right") return 0;
  return -1;
}

}  // namespace

const char* to_string(DistalRules rules) noexcept {
  switch (rules) {
    case DistalRules::kConjunctive:
      return "conjunctive";
    case DistalRules::kConjunctiveAsOwn:
      return "conjunctive_as_own";
    case DistalRules::kOneInput:
      break;
  }
  return "one_input";
}

fuzzy::Model conjunctive_model(const fuzzy::Model& model, std::size_t link, std::size_t links,
                               const std::string& source, ConjunctiveConsequent consequent) {
  if (link + 1 >= links) return model;  // the most distal unit: Table 1 alone
  const std::string what = source + ": conjunctive distal rules: ";
  const auto find = [&](const std::string& name) {
    const std::size_t i = fuzzy::find_input(model, name);
    if (i == fuzzy::npos) throw std::invalid_argument(what + "no input named '" + name + "'");
    return i;
  };
  const std::size_t dt = find("delta_theta");
  std::vector<std::size_t> d{find("distance")};
  for (std::size_t k = link + 2; k <= links; ++k) d.push_back(find("distal_distance_" + std::to_string(k)));
  for (const std::size_t i : d) {
    for (const auto& term : model.inputs[i].terms) {
      if (danger(term.name) < 0) {
        throw std::invalid_argument(what + "input '" + model.inputs[i].name + "' has term '" + term.name +
                                    "' (expected far_left, left, close_left, close_right, right, far_right)");
      }
    }
  }
  if (model.outputs.size() != 1) throw std::invalid_argument(what + "one output (tau) expected");
  const fuzzy::OutputVariable& tau = model.outputs[0];
  // Table 1: cell[(Δθ term, distance term)] = output term; the one-input
  // distal rules: distal[(input, term)] = output term.
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> cell, distal;
  for (const fuzzy::Rule& r : model.rules) {
    const bool is_distal = std::any_of(r.antecedents.begin(), r.antecedents.end(), [&](const auto& a) {
      return std::find(d.begin() + 1, d.end(), a.input) != d.end();
    });
    if (r.consequents.size() != 1 || r.weight != 1.0)
      throw std::invalid_argument(what + "every rule needs one consequent and weight 1");
    if (is_distal) {
      if (r.antecedents.size() != 1)
        throw std::invalid_argument(what + "a rule on a distal distance must have that one antecedent");
      distal[{r.antecedents[0].input, r.antecedents[0].term}] = r.consequents[0].term;
      continue;
    }
    std::size_t b = fuzzy::npos, a = fuzzy::npos;
    for (const auto& ant : r.antecedents) {
      if (ant.input == dt) b = ant.term;
      if (ant.input == d[0]) a = ant.term;
    }
    if (r.antecedents.size() != 2 || b == fuzzy::npos || a == fuzzy::npos)
      throw std::invalid_argument(what +
                                  "a rule without a distal input must be one cell of the delta_theta x "
                                  "distance table");
    if (!cell.emplace(std::make_pair(b, a), r.consequents[0].term).second)
      throw std::invalid_argument(what + "a delta_theta x distance cell twice");
  }
  const auto& dterms = model.inputs[d[0]].terms;
  const std::size_t nb = model.inputs[dt].terms.size();
  if (cell.size() != nb * dterms.size()) {
    throw std::invalid_argument(what + "the full delta_theta x distance table is needed (" +
                                std::to_string(nb * dterms.size()) + " cells), the file has " +
                                std::to_string(cell.size()));
  }
  const auto value = [&](std::size_t term) { return fuzzy::representative_value(tau, term); };
  // The output term nearest to v; on a tie the one nearest to `toward`.
  const auto nearest = [&](double v, double toward) {
    std::size_t best = 0;
    for (std::size_t t = 1; t < tau.terms.size(); ++t) {
      const double e = std::abs(value(t) - v), eb = std::abs(value(best) - v);
      if (e < eb - 1e-9 ||
          (std::abs(e - eb) <= 1e-9 && std::abs(value(t) - toward) < std::abs(value(best) - toward)))
        best = t;
    }
    return best;
  };
  fuzzy::Model out = model;
  out.rules.clear();
  std::vector<std::size_t> tuple(d.size(), 0);  // a term of every distance input
  const auto name = [&](std::size_t k) -> const std::string& {
    return model.inputs[d[k]].terms[tuple[k]].name;
  };
  for (;;) {
    // The most dangerous term of the tuple, the most proximal link's on ties.
    std::size_t worst = 0;
    for (std::size_t k = 1; k < d.size(); ++k) {
      if (danger(name(k)) > danger(name(worst))) worst = k;
    }
    const std::size_t as_own = fuzzy::find_term(dterms, name(worst));
    if (as_own == fuzzy::npos)
      throw std::invalid_argument(what + "'distance' has no term '" + name(worst) + "'");
    const auto rule_of_file = distal.find({d[worst], tuple[worst]});
    for (std::size_t b = 0; b < nb; ++b) {
      std::size_t c = cell.at({b, tuple[0]});  // Table 1 on the unit's own distance
      if (worst > 0) {
        if (consequent == ConjunctiveConsequent::kAsOwn) {
          c = cell.at({b, as_own});
        } else if (rule_of_file != distal.end()) {
          // kMerged: what the file's two rules give at full membership.
          c = nearest(0.5 * (value(c) + value(rule_of_file->second)), value(rule_of_file->second));
        }
      }
      fuzzy::Rule r;
      for (std::size_t k = 0; k < d.size(); ++k) r.antecedents.push_back({d[k], tuple[k]});
      r.antecedents.push_back({dt, b});
      r.consequents.push_back({0, c});
      out.rules.push_back(std::move(r));
    }
    std::size_t k = 0;  // next tuple, odometer order
    while (k < d.size() && ++tuple[k] == model.inputs[d[k]].terms.size()) tuple[k++] = 0;
    if (k == d.size()) break;
  }
  out.name = model.name + "-conjunctive";
  return out;
}

LinkUnit LinkUnit::conjunctive(ConjunctiveConsequent consequent) const {
  return LinkUnit(fuzzy::Controller(
                      conjunctive_model(controller_.model(), link_, link_ + distances_, source_, consequent)),
                  link_, link_ + distances_, source_);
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
  if (options_.distal_rules != DistalRules::kOneInput) {
    const auto c = options_.distal_rules == DistalRules::kConjunctiveAsOwn ? ConjunctiveConsequent::kAsOwn
                                                                           : ConjunctiveConsequent::kMerged;
    for (LinkUnit& u : units_) u = u.conjunctive(c);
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
