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

/// t-norm for AND (conjunction) and for Mamdani implication. Minimum and
/// Product are the chapter's (fast path); the others are fuzzylite's, as is
/// None (no operator: a rule needing one is refused).
enum class Norm {
  Minimum,
  Product,
  BoundedDifference,
  DrasticProduct,
  EinsteinProduct,
  HamacherProduct,
  NilpotentMinimum,
  None
};

/// s-norm for OR (disjunction) and for aggregation; fuzzylite's set.
enum class SNorm {
  None,
  Maximum,
  AlgebraicSum,
  BoundedSum,
  DrasticSum,
  EinsteinSum,
  HamacherSum,
  NilpotentMaximum,
  NormalizedSum,
  UnboundedSum
};

/// Weighted average: Eq. (5) for membership-set outputs (over each set's
/// representative value), Eqs. (11) and (17) for Constant/Linear outputs;
/// with WeightedType::Tsukamoto, fuzzylite's Tsukamoto inference.
/// Centroid: sampled centroid of the aggregated implied output sets. The
/// others are fuzzylite's: Bisector, the smallest/mean/largest of the
/// maximum (sampled like Centroid) and the weighted sum.
enum class Defuzzifier {
  WeightedAverage,
  Centroid,
  Bisector,
  SmallestOfMaximum,
  MeanOfMaximum,
  LargestOfMaximum,
  WeightedSum
};

/// How WeightedAverage/WeightedSum read a term: its value (TakagiSugeno),
/// fuzzylite's inverse of the set at the activation degree (Tsukamoto), or
/// by the first activated term's type (Automatic, as fuzzylite).
enum class WeightedType { TakagiSugeno, Tsukamoto, Automatic };

/// Mamdani: outputs have membership sets. Sugeno: Constant/Linear/Function
/// outputs. Hybrid: each output has its own kind (fuzzylite allows it).
enum class EngineKind { Mamdani, Sugeno, Hybrid };

/// fuzzylite's hedges; `any` makes a proposition 1 whatever the value.
enum class Hedge { Any, Extremely, Not, Seldom, Somewhat, Very };

/// fuzzylite's activation methods of a rule block.
struct Activation {
  enum class Kind { General, First, Last, Highest, Lowest, Proportional, Threshold };
  enum class Comparison { Less, LessOrEqual, Equal, NotEqual, GreaterOrEqual, Greater };
  Kind kind = Kind::General;
  int rules = 1;         ///< First, Last, Highest, Lowest: how many rules may fire
  double threshold = 0;  ///< First, Last: minimum degree; Threshold: the value compared with
  Comparison comparison = Comparison::GreaterOrEqual;  ///< Threshold
};

struct InputVariable {
  std::string name;
  std::string description;
  std::string units;
  double min = 0.0;
  double max = 1.0;
  bool lock_range = false;  ///< clamp the input into [min, max] before fuzzification
  std::vector<Term> terms;
  bool enabled = true;  ///< a disabled input makes every proposition on it 0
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
  bool enabled = true;         ///< a disabled output keeps its value and takes no rule
  /// How the implied sets of the rules are combined (Centroid and the other
  /// sampled defuzzifiers; None is fuzzylite's "none": the degrees are summed
  /// where an output is read by a rule).
  SNorm aggregation = SNorm::Maximum;
  WeightedType weighted = WeightedType::TakagiSugeno;  ///< WeightedAverage and WeightedSum
  std::vector<Term> terms;
};

struct Antecedent {
  std::size_t input;  ///< index into Model::inputs
  std::size_t term;   ///< index into that input's terms
};

struct Consequent {
  std::size_t output;
  std::size_t term;
  std::vector<Hedge> hedges = {};  ///< applied right to left to the degree (fuzzylite)
};

/// One token of a rule's antecedent in postfix order: a proposition
/// "variable is [hedges] term" (on an input, or on an output's rules fired
/// so far), or AND/OR of the two values below it.
struct RuleToken {
  enum class Kind { Proposition, And, Or };
  Kind kind = Kind::Proposition;
  bool output = false;  ///< the variable is Model::outputs[variable]
  std::size_t variable = 0;
  std::size_t term = 0;            ///< ignored when the last hedge is Any
  std::vector<Hedge> hedges = {};  ///< as written, applied right to left
};

/// IF a1 AND a2 AND ... THEN c1 AND c2 ... WITH weight. Inputs a rule does
/// not mention do not restrict it ("don't care"). A rule of fuzzylite's
/// whole language (OR, hedges, parentheses, outputs in the antecedent) has
/// its antecedent in `expression` instead, and `antecedents` is empty.
struct Rule {
  std::vector<Antecedent> antecedents;
  std::vector<Consequent> consequents;
  double weight = 1.0;
  std::vector<RuleToken> expression = {};  ///< postfix; empty: AND of `antecedents`
  std::size_t block = 0;                   ///< index into Model::blocks (when it is not empty)
};

/// A fuzzylite rule block: its rules are those with Rule::block == its index.
struct RuleBlock {
  std::string name;
  std::string description;
  bool enabled = true;
  Norm conjunction = Norm::Minimum;
  SNorm disjunction = SNorm::Maximum;
  Norm implication = Norm::Minimum;
  Activation activation;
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
  /// Empty: one block of `conjunction` and `implication` (the chapter's).
  /// Otherwise fuzzylite's rule blocks, evaluated in order; `conjunction`
  /// and `implication` are then unused.
  std::vector<RuleBlock> blocks = {};
};

/// True when the model uses only what the chapter's fast path evaluates
/// (the shapes through Sigmoid, height 1, AND rules, one block of
/// Minimum/Product, Centroid with Maximum or Eq. (5)/Takagi-Sugeno weighted
/// averages); otherwise Controller evaluates it through the general
/// interpreter of fuzzylite's semantics.
bool fast_path_eligible(const Model& model);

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
std::string_view to_string(SNorm norm) noexcept;
std::string_view to_string(Hedge hedge) noexcept;
std::string_view to_string(WeightedType type) noexcept;
std::string_view to_string(Activation::Kind kind) noexcept;
std::string_view to_string(Activation::Comparison comparison) noexcept;

/// True for the sampled defuzzifiers (Centroid, Bisector, *OfMaximum).
bool is_integral(Defuzzifier defuzzifier) noexcept;

}  // namespace fzm::fuzzy
