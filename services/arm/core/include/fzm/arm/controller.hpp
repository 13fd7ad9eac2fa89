#pragma once
/// @file
/// The arm's fuzzy controller (chapter §3.1-3.2), without DDS: one unit per
/// link j, fed Δθ_j = θ_j − θ_j,target and the signed distance to the
/// nearest obstacle on the left, then on the right; the two commands are
/// superposed. Proximal units also receive the distal links' distances on
/// the same side (the rule form after Table 1).
///
/// Signs (chapter §3.2 and REP-103 agree): left = CCW side; left distances
/// negative, right positive; Δθ > 0 when the target is CW ("on the right");
/// τ > 0 turns the link CCW ("to the left").

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "fzm/fuzzy/controller.hpp"

namespace fzm::arm {

/// The nearest obstacle on each side of one link inside its scan area, as
/// the simulator reports it (fzm::msg::LinkDistance).
struct LinkSense {
  bool left_detected = false;
  double left_m = 0.0;  ///< <= 0 when detected
  bool right_detected = false;
  double right_m = 0.0;  ///< >= 0 when detected
};

enum class Side { kLeft, kRight };

enum class ConjunctiveConsequent;  // below

/// One link's fuzzy unit: a controller with one output τ_j and inputs found
/// by name, in any order (config/controllers/arm_link*.yaml):
///   `delta_theta`          Δθ_j [rad]
///   `distance`             d_j [m], this link's signed distance
///   `distal_distance_<k>`  d_k [m] for every more distal link k (1-based),
///                          k = j+1 … n (the rule form after Table 1).
class LinkUnit {
 public:
  /// Checks the controller's shape for link `link` (0-based) of an arm of
  /// `links` links; throws std::invalid_argument naming `source` otherwise.
  LinkUnit(fuzzy::Controller controller, std::size_t link, std::size_t links, std::string source);

  std::size_t link() const noexcept { return link_; }
  /// Number of distance inputs (this link and the distal ones).
  std::size_t distance_inputs() const noexcept { return distances_; }
  const std::string& source() const noexcept { return source_; }

  /// The value fed for "no obstacle" on `side` for distance input `k`
  /// (0 = this link): the near end of the input's universe, i.e. its min
  /// ("far left") or max ("far right").
  double far_value(std::size_t k, Side side) const noexcept;

  /// τ for one side: distances[k] is the (already encoded) distance of link
  /// link()+k. Allocates nothing.
  double evaluate(double delta_theta_rad, std::span<const double> distances);

  /// This unit with its rule base in the chapter's conjunctive form (§3.2,
  /// after Table 1): conjunctive_model() of its model. The most distal unit
  /// (no distal inputs) is returned unchanged.
  LinkUnit conjunctive(ConjunctiveConsequent consequent) const;
  const fuzzy::Controller& controller() const noexcept { return controller_; }

 private:
  fuzzy::Controller controller_;
  std::size_t link_;
  std::size_t distances_;
  std::string source_;
  std::size_t delta_index_ = 0;              // model input of Δθ_j
  std::vector<std::size_t> distance_index_;  // model input of d_{j+k}
  std::vector<double> far_left_, far_right_;
  std::vector<double> inputs_;  // scratch, sized once
};

/// How a proximal unit's rules use the distal links' distances
/// (docs/arm.md, "The two distal rule forms").
enum class DistalRules {
  /// The files' rules as written: Table 1 on (Δθ_j, d_j) plus one-input
  /// rules `IF distal_distance_k is close_left THEN ...` (don't-care on the
  /// rest), averaged in by Eq. (5).
  kOneInput,
  /// The chapter's rule form, every rule `IF d_j is A_j AND ... AND d_n is
  /// A_n AND Δθ_j is B THEN τ` (conjunctive_model(), ConjunctiveConsequent::kMerged).
  kConjunctive,
  /// The same form, ConjunctiveConsequent::kAsOwn.
  kConjunctiveAsOwn,
};

/// The consequent of a conjunctive rule whose most dangerous distance term
/// (close over left/right over far; ties: the most proximal link's, the
/// unit's own first) is a distal link's.
enum class ConjunctiveConsequent {
  /// The Table 1 cell of the unit's own distance term averaged with the
  /// file's one-input rule for that distal term (Rb for close_left, Lb for
  /// close_right), rounded to the nearest output term (ties: towards the
  /// distal rule's): the files' knowledge, in the chapter's form.
  kMerged,
  /// The Table 1 cell of the distal term itself: the proximal link reacts as
  /// if it were itself that close.
  kAsOwn,
};

struct ControllerOptions {
  bool propagation = true;
  double propagation_range_m = 0.0;  ///< see ArmParams (both forms)
  double output_gain = 1.0;
  DistalRules distal_rules = DistalRules::kOneInput;
};

/// The conjunctive rule base of the unit of link `link` (0-based) of an arm
/// of `links` links, built with the engine's types from the unit's own
/// rules: its Table 1 (the rules on exactly delta_theta and distance, every
/// cell once) and its one-input distal rules. For every Δθ term B and every
/// tuple of distance terms (A_j, ..., A_n) one rule `IF d_j is A_j AND ...
/// AND d_n is A_n AND Δθ_j is B THEN c`: c = Table1[B][A_j] when the tuple's
/// most dangerous term is the unit's own (so with every distal link clear the
/// unit is Table 1 exactly), else as `consequent` says. Product AND and Eq.
/// (5) as the file says. The most distal unit is returned unchanged. Throws
/// std::invalid_argument naming `source` if the table is incomplete, a rule
/// has another shape, or a distance term is not one of far_left, left,
/// close_left, close_right, right, far_right.
fuzzy::Model conjunctive_model(const fuzzy::Model& model, std::size_t link, std::size_t links,
                               const std::string& source,
                               ConjunctiveConsequent consequent = ConjunctiveConsequent::kMerged);

/// "one_input", "conjunctive", "conjunctive_as_own".
const char* to_string(DistalRules rules) noexcept;

/// What one unit computed in one step (for tests, figures and logs).
struct UnitTrace {
  double left = 0.0;   ///< τ from the left pass
  double right = 0.0;  ///< τ from the right pass
  double tau = 0.0;    ///< clamp(gain · (left + right), -1, 1)
};

/// The whole arm: n units. step() allocates nothing.
class ArmController {
 public:
  /// units[j] controls link j; throws std::invalid_argument if the units do
  /// not form an arm (link indices 0..n-1 in order).
  ArmController(std::vector<LinkUnit> units, ControllerOptions options);

  std::size_t links() const noexcept { return units_.size(); }
  const ControllerOptions& options() const noexcept { return options_; }
  const LinkUnit& unit(std::size_t j) const { return units_.at(j); }

  /// delta_theta[j] = θ_j − θ_j,target; senses[j] = link j's scan;
  /// writes tau[j] and, if trace is not empty, trace[j]. Sizes must equal
  /// links() (asserted).
  void step(std::span<const double> delta_theta, std::span<const LinkSense> senses, std::span<double> tau,
            std::span<UnitTrace> trace = {});

  /// The encoded distance of link k for side `side` as unit j sees it: the
  /// measured value when detected, else the far value; for k > j with
  /// propagation off, always the far value.
  double encoded_distance(std::size_t j, std::size_t k, Side side, const LinkSense& sense) const noexcept;

 private:
  std::vector<LinkUnit> units_;
  ControllerOptions options_;
  std::vector<double> scratch_;  // distances of one pass, sized n
};

/// Loads one unit per controller file (base outwards).
std::vector<LinkUnit> load_units(const std::vector<std::filesystem::path>& files);

}  // namespace fzm::arm
