#pragma once
/// @file
/// A controller as plain data: variables, terms, rules and operators. Build
/// one in code or load it (io.hpp), then compile it into a Controller.

#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "fzm/fuzzy/term.hpp"

namespace fzm::fuzzy {

/// t-norm for AND (conjunction) and for Mamdani implication.
enum class Norm { Minimum, Product };

/// Weighted average: Eq. (5) for membership-set outputs (over each set's
/// representative value), Eqs. (11) and (17) for Constant/Linear outputs.
/// Centroid: sampled centroid of the max-aggregated implied output sets.
enum class Defuzzifier { WeightedAverage, Centroid };

/// Mamdani: outputs have membership sets. Sugeno: Constant/Linear outputs.
enum class EngineKind { Mamdani, Sugeno };

struct InputVariable {
  std::string name;
  std::string description;
  std::string units;
  double min = 0.0;
  double max = 1.0;
  bool lock_range = false;  ///< clamp the input into [min, max] before fuzzification
  std::vector<Term> terms;
};

struct OutputVariable {
  std::string name;
  std::string description;
  std::string units;
  double min = 0.0;
  double max = 1.0;
  Defuzzifier defuzzifier = Defuzzifier::WeightedAverage;
  int resolution = 100;  ///< centroid samples over [min, max] (midpoint rule, as fuzzylite 6)
  /// Output when no rule fires (or the aggregated set has no area); may be NaN
  /// if the user asks for it explicitly.
  double default_value = std::numeric_limits<double>::quiet_NaN();
  bool lock_range = false;     ///< clamp the result into [min, max]
  bool lock_previous = false;  ///< when no rule fires, repeat the last finite output
  std::vector<Term> terms;
};

struct Antecedent {
  std::size_t input;  ///< index into Model::inputs
  std::size_t term;   ///< index into that input's terms
};

struct Consequent {
  std::size_t output;
  std::size_t term;
};

/// IF a1 AND a2 AND ... THEN c1 AND c2 ... WITH weight. Inputs a rule does
/// not mention do not restrict it ("don't care").
struct Rule {
  std::vector<Antecedent> antecedents;
  std::vector<Consequent> consequents;
  double weight = 1.0;
};

struct Model {
  std::string name;
  std::string description;
  EngineKind kind = EngineKind::Sugeno;
  Norm conjunction = Norm::Product;  ///< the chapter uses the product, Eqs. (10), (16)
  Norm implication = Norm::Minimum;  ///< Mamdani centroid only
  std::vector<InputVariable> inputs;
  std::vector<OutputVariable> outputs;
  std::vector<Rule> rules;
};

/// A controller that cannot be evaluated: bad parameters, dangling indices,
/// output terms that do not fit the engine kind.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws ModelError naming the first problem found. Besides the structure,
/// every term must fit its variable's universe [min, max] (width w): a
/// Sugeno constant and a set's representative value inside it, a membership
/// function's break points and centre within [min - w, max + w] (shoulders
/// may reach past the ends) and some of its support inside [min, max].
void validate(const Model& model);

/// Why `term` does not fit a variable over [min, max] (see validate), or "".
std::string term_range_problem(const Term& term, double min, double max);

/// Representative value of membership-set output term `term` for Eq. (5):
/// Term::value if given, else the centroid of the set over [min, max]
/// (exact for piecewise-linear sets). Throws ModelError if the set has no
/// area inside the range. For Constant terms, the constant.
double representative_value(const OutputVariable& output, std::size_t term);

/// Index of the named variable/term, or npos.
inline constexpr std::size_t npos = static_cast<std::size_t>(-1);
std::size_t find_input(const Model& model, std::string_view name) noexcept;
std::size_t find_output(const Model& model, std::string_view name) noexcept;
std::size_t find_term(const std::vector<Term>& terms, std::string_view name) noexcept;

std::string_view to_string(EngineKind kind) noexcept;
std::string_view to_string(Norm norm) noexcept;
std::string_view to_string(Defuzzifier defuzzifier) noexcept;

}  // namespace fzm::fuzzy
