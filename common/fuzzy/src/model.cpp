#include "fzm/fuzzy/model.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <sstream>
#include <type_traits>

#include "mf.hpp"

namespace fzm::fuzzy {
namespace {

bool is_identifier(std::string_view name) {
  if (name.empty()) return false;
  if (!(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.';
  });
}

[[noreturn]] void fail(const std::string& message) {
  throw ModelError(message);
}

void check_terms(const std::string& what, const std::vector<Term>& terms) {
  if (terms.empty()) fail(what + " has no terms");
  std::set<std::string> seen;
  for (const Term& term : terms) {
    if (!is_identifier(term.name)) fail(what + ": term name '" + term.name + "' is not an identifier");
    if (!seen.insert(term.name).second) fail(what + ": duplicate term '" + term.name + "'");
    if (std::string problem = check_shape(term.shape); !problem.empty())
      fail(what + ", term '" + term.name + "': " + problem);
    if (term.value && !std::isfinite(*term.value))
      fail(what + ", term '" + term.name + "': value must be finite");
  }
}

void check_terms_fit(const std::string& what, const std::vector<Term>& terms, double min, double max) {
  for (const Term& term : terms) {
    if (std::string problem = term_range_problem(term, min, max); !problem.empty())
      fail(what + ", term '" + term.name + "': " + problem);
  }
}

void check_range(const std::string& what, double min, double max) {
  if (!std::isfinite(min) || !std::isfinite(max) || !(min < max))
    fail(what + ": range must be finite with min < max");
}

// Sorted points where the shape's formula changes, for exact piecewise
// integration; empty for smooth shapes.
std::vector<double> vertices(const Shape& shape) {
  const detail::Mf f = detail::flatten(shape);
  switch (f.kind) {
    case detail::MfKind::Trapezoid:
      return {f.p0, f.p1, f.p2, f.p3};
    case detail::MfKind::Triangle:
      return {f.p0, f.p1, f.p2};
    case detail::MfKind::LeftShoulder:
    case detail::MfKind::RightShoulder:
    case detail::MfKind::Rectangle:
      return {f.p0, f.p1};
    default:
      if (const auto* d = std::get_if<Discrete>(&shape)) return d->x;
      return {};
  }
}

// The points that place a membership function on its axis (not its widths).
std::vector<double> positions(const Shape& shape) {
  return std::visit(
      [](const auto& t) -> std::vector<double> {
        using S = std::decay_t<decltype(t)>;
        if constexpr (std::is_same_v<S, Trapezoid>) return {t.ml, t.mcl, t.mcr, t.mr};
        if constexpr (std::is_same_v<S, Triangle>) return {t.a, t.b, t.c};
        if constexpr (std::is_same_v<S, LeftShoulder>) return {t.mcr, t.mr};
        if constexpr (std::is_same_v<S, RightShoulder>) return {t.ml, t.mcl};
        if constexpr (std::is_same_v<S, Rectangle>) return {t.start, t.end};
        if constexpr (std::is_same_v<S, Gaussian>) return {t.mean};
        if constexpr (std::is_same_v<S, Bell>) return {t.center};
        if constexpr (std::is_same_v<S, Sigmoid>) return {t.inflection};
        if constexpr (std::is_same_v<S, ZShape> || std::is_same_v<S, SShape>) return {t.start, t.end};
        if constexpr (std::is_same_v<S, PiShape>)
          return {t.bottom_left, t.top_left, t.top_right, t.bottom_right};
        if constexpr (std::is_same_v<S, Cosine> || std::is_same_v<S, Spike>) return {t.center};
        if constexpr (std::is_same_v<S, Concave>) return {t.inflection, t.end};
        if constexpr (std::is_same_v<S, Binary>) return {t.start};
        if constexpr (std::is_same_v<S, SigmoidDifference> || std::is_same_v<S, SigmoidProduct>)
          return {t.left, t.right};
        if constexpr (std::is_same_v<S, GaussianProduct>) return {t.mean_a, t.mean_b};
        if constexpr (std::is_same_v<S, Discrete>) return {t.x.front(), t.x.back()};
        return {};
      },
      shape);
}

std::string number_text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

std::string term_range_problem(const Term& term, double min, double max) {
  const std::string range = "[" + number_text(min) + ", " + number_text(max) + "]";
  if (const auto* c = std::get_if<Constant>(&term.shape)) {
    if (!(c->value >= min && c->value <= max))
      return "constant " + number_text(c->value) + " outside the output range " + range;
    return "";
  }
  if (term.value && !(*term.value >= min && *term.value <= max))
    return "value " + number_text(*term.value) + " outside the range " + range;
  if (!is_membership(term.shape)) return "";
  const double w = max - min;
  for (const double p : positions(term.shape)) {
    if (!(p >= min - w && p <= max + w))
      return std::string(shape_name(term.shape)) + " parameter " + number_text(p) +
             " too far outside the range " + range + " (at most one range width past either end)";
  }
  const Interval sup = support(term.shape);
  if (!(sup.lo <= max && sup.hi >= min))
    return std::string(shape_name(term.shape)) + " is 0 everywhere inside the range " + range;
  return "";
}

double representative_value(const OutputVariable& output, std::size_t term) {
  const Term& t = output.terms.at(term);
  if (t.value) return *t.value;
  if (const auto* c = std::get_if<Constant>(&t.shape)) return c->value;
  if (!is_membership(t.shape))
    fail("output '" + output.name + "', term '" + t.name + "' has no single value");
  // Centroid over [min, max]. Two-point Gauss-Legendre per piece uses only
  // interior points (vertical sides are harmless) and is exact for the
  // quadratic x * mu(x) of a linear piece; smooth shapes get 4096 pieces.
  std::vector<double> cuts{output.min, output.max};
  for (double v : vertices(t.shape)) {
    if (v > output.min && v < output.max) cuts.push_back(v);
  }
  if (cuts.size() == 2 && (vertices(t.shape).empty() || std::holds_alternative<Discrete>(t.shape))) {
    for (int i = 1; i < 4096; ++i) cuts.push_back(output.min + (output.max - output.min) * i / 4096.0);
  }
  std::sort(cuts.begin(), cuts.end());
  const double g = 1.0 / std::sqrt(3.0);
  double area = 0, moment = 0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double h = (cuts[i + 1] - cuts[i]) / 2, m = (cuts[i + 1] + cuts[i]) / 2;
    if (h <= 0) continue;
    for (double x : {m - g * h, m + g * h}) {
      const double y = t.height * membership(t.shape, x);
      area += h * y;
      moment += h * y * x;
    }
  }
  if (!(area > 0))
    fail("output '" + output.name + "', term '" + t.name +
         "' has no area inside the output range; give it a value");
  return moment / area;
}

namespace {
// What inputs and outputs share: a unique identifier, a finite range, terms
// that are valid and fit it.
void check_variable(const std::string& what, const std::string& name, double min, double max,
                    const std::vector<Term>& terms, std::set<std::string>& names) {
  if (!is_identifier(name)) fail(what + ": name is not an identifier");
  if (!names.insert(name).second) fail(what + ": duplicate variable name");
  check_range(what, min, max);
  check_terms(what, terms);
  check_terms_fit(what, terms, min, max);
}
}  // namespace

void validate(const Model& model) {
  if (model.inputs.empty()) fail("the controller has no inputs");
  if (model.outputs.empty()) fail("the controller has no outputs");
  std::set<std::string> names;
  for (const InputVariable& in : model.inputs) {
    const std::string what = "input '" + in.name + "'";
    check_variable(what, in.name, in.min, in.max, in.terms, names);
    for (const Term& t : in.terms) {
      if (!is_membership(t.shape) && !std::holds_alternative<Function>(t.shape))
        fail(what + ", term '" + t.name + "': inputs take membership functions only");
    }
  }
  for (const OutputVariable& out : model.outputs) {
    const std::string what = "output '" + out.name + "'";
    check_variable(what, out.name, out.min, out.max, out.terms, names);
    for (std::size_t i = 0; i < out.terms.size(); ++i) {
      const Term& t = out.terms[i];
      const bool mf = is_membership(t.shape);
      const bool function = std::holds_alternative<Function>(t.shape);
      if (model.kind == EngineKind::Mamdani && !mf && !function)
        fail(what + ", term '" + t.name + "': a Mamdani output takes membership functions");
      if (model.kind == EngineKind::Sugeno && mf)
        fail(what + ", term '" + t.name + "': a Sugeno output takes constant, linear or function terms");
      if (is_integral(out.defuzzifier) && !mf && !function)
        fail(what + ", term '" + t.name + "': " + std::string(to_string(out.defuzzifier)) +
             " needs membership functions");
      if (const auto* lin = std::get_if<Linear>(&t.shape);
          lin && lin->coefficients.size() != model.inputs.size())
        fail(what + ", term '" + t.name + "': linear needs one coefficient per input (" +
             std::to_string(model.inputs.size()) + ") plus the constant");
      if (mf && !is_integral(out.defuzzifier) && out.weighted == WeightedType::TakagiSugeno)
        (void)representative_value(out, i);
    }
    if (is_integral(out.defuzzifier)) {
      if (model.kind == EngineKind::Sugeno)
        fail(what + ": " + std::string(to_string(out.defuzzifier)) + " needs membership-set outputs");
      if (out.resolution < 1 || out.resolution > 1000000) fail(what + ": resolution must be in [1, 1000000]");
      if (out.aggregation == SNorm::None)
        fail(what + ": " + std::string(to_string(out.defuzzifier)) + " needs an aggregation");
    }
  }
  if (model.rules.empty()) fail("the controller has no rules");
  for (std::size_t r = 0; r < model.rules.size(); ++r) {
    const Rule& rule = model.rules[r];
    const std::string what = "rule " + std::to_string(r + 1);
    if (rule.antecedents.empty() && rule.expression.empty()) fail(what + ": no antecedent");
    if (!rule.antecedents.empty() && !rule.expression.empty())
      fail(what + ": antecedents and an expression are exclusive");
    const std::size_t blocks = std::max<std::size_t>(1, model.blocks.size());
    if (rule.block >= blocks) fail(what + ": no rule block " + std::to_string(rule.block));
    const Norm conj = model.blocks.empty() ? model.conjunction : model.blocks[rule.block].conjunction;
    const Norm impl = model.blocks.empty() ? model.implication : model.blocks[rule.block].implication;
    const SNorm disj = model.blocks.empty() ? SNorm::Maximum : model.blocks[rule.block].disjunction;
    if (rule.antecedents.size() > 1 && conj == Norm::None)
      fail(what + ": uses 'and' but the conjunction is none");
    std::size_t depth = 0;
    for (const RuleToken& t : rule.expression) {
      if (t.kind == RuleToken::Kind::Proposition) {
        const bool any = !t.hedges.empty() && t.hedges.back() == Hedge::Any;
        if (t.output ? t.variable >= model.outputs.size() : t.variable >= model.inputs.size())
          fail(what + ": proposition on a missing variable");
        const auto& terms = t.output ? model.outputs[t.variable].terms : model.inputs[t.variable].terms;
        if (!any && t.term >= terms.size()) fail(what + ": proposition on a missing term");
        ++depth;
        continue;
      }
      if (depth < 2) fail(what + ": operator without two operands");
      --depth;
      if (t.kind == RuleToken::Kind::And && conj == Norm::None)
        fail(what + ": uses 'and' but the conjunction is none");
      if (t.kind == RuleToken::Kind::Or && disj == SNorm::None)
        fail(what + ": uses 'or' but the disjunction is none");
    }
    if (!rule.expression.empty() && depth != 1) fail(what + ": the antecedent is not one expression");
    if (rule.consequents.empty()) fail(what + ": no consequent");
    if (!std::isfinite(rule.weight) || rule.weight < 0) fail(what + ": weight must be finite and >= 0");
    std::vector<bool> seen_in(model.inputs.size()), seen_out(model.outputs.size());
    for (const Antecedent& a : rule.antecedents) {
      if (a.input >= model.inputs.size() || a.term >= model.inputs[a.input].terms.size())
        fail(what + ": antecedent refers to a missing input or term");
      if (seen_in[a.input]) fail(what + ": input '" + model.inputs[a.input].name + "' appears twice");
      seen_in[a.input] = true;
    }
    for (const Consequent& c : rule.consequents) {
      if (c.output >= model.outputs.size() || c.term >= model.outputs[c.output].terms.size())
        fail(what + ": consequent refers to a missing output or term");
      if (seen_out[c.output]) fail(what + ": output '" + model.outputs[c.output].name + "' appears twice");
      seen_out[c.output] = true;
      if (is_integral(model.outputs[c.output].defuzzifier) && impl == Norm::None)
        fail(what + ": output '" + model.outputs[c.output].name + "' needs an implication");
    }
  }
}

bool is_integral(Defuzzifier d) noexcept {
  return d != Defuzzifier::WeightedAverage && d != Defuzzifier::WeightedSum;
}

bool fast_path_eligible(const Model& m) {
  if (m.kind == EngineKind::Hybrid || !m.blocks.empty()) return false;
  auto fast_norm = [](Norm n) { return n == Norm::Minimum || n == Norm::Product; };
  if (!fast_norm(m.conjunction) || !fast_norm(m.implication)) return false;
  auto fast_terms = [](const std::vector<Term>& terms) {
    for (const Term& t : terms) {
      if (t.shape.index() > 9 /* Linear: the chapter's shapes come first */ || t.height != 1.0) return false;
    }
    return true;
  };
  for (const InputVariable& in : m.inputs) {
    if (!in.enabled || !fast_terms(in.terms)) return false;
  }
  for (const OutputVariable& out : m.outputs) {
    if (!out.enabled || !fast_terms(out.terms)) return false;
    if (out.defuzzifier == Defuzzifier::Centroid) {
      if (out.aggregation != SNorm::Maximum) return false;
    } else if (out.defuzzifier != Defuzzifier::WeightedAverage ||
               out.weighted != WeightedType::TakagiSugeno) {
      return false;
    }
  }
  for (const Rule& r : m.rules) {
    if (!r.expression.empty() || r.block != 0) return false;
    for (const Consequent& c : r.consequents) {
      if (!c.hedges.empty()) return false;
    }
  }
  return true;
}

std::size_t find_input(const Model& model, std::string_view name) noexcept {
  for (std::size_t i = 0; i < model.inputs.size(); ++i) {
    if (model.inputs[i].name == name) return i;
  }
  return npos;
}

std::size_t find_output(const Model& model, std::string_view name) noexcept {
  for (std::size_t i = 0; i < model.outputs.size(); ++i) {
    if (model.outputs[i].name == name) return i;
  }
  return npos;
}

std::size_t find_term(const std::vector<Term>& terms, std::string_view name) noexcept {
  for (std::size_t i = 0; i < terms.size(); ++i) {
    if (terms[i].name == name) return i;
  }
  return npos;
}

std::string_view to_string(EngineKind kind) noexcept {
  static constexpr std::string_view k[] = {"mamdani", "sugeno", "hybrid"};
  return k[static_cast<int>(kind)];
}
std::string_view to_string(Norm norm) noexcept {
  static constexpr std::string_view k[] = {
      "minimum",          "product",          "bounded_difference", "drastic_product",
      "einstein_product", "hamacher_product", "nilpotent_minimum",  "none"};
  return k[static_cast<int>(norm)];
}
std::string_view to_string(SNorm norm) noexcept {
  static constexpr std::string_view k[] = {
      "none",         "maximum",      "algebraic_sum",     "bounded_sum",    "drastic_sum",
      "einstein_sum", "hamacher_sum", "nilpotent_maximum", "normalized_sum", "unbounded_sum"};
  return k[static_cast<int>(norm)];
}
std::string_view to_string(Defuzzifier d) noexcept {
  static constexpr std::string_view k[] = {"weighted_average",    "centroid",        "bisector",
                                           "smallest_of_maximum", "mean_of_maximum", "largest_of_maximum",
                                           "weighted_sum"};
  return k[static_cast<int>(d)];
}
std::string_view to_string(Hedge h) noexcept {
  static constexpr std::string_view k[] = {"any", "extremely", "not", "seldom", "somewhat", "very"};
  return k[static_cast<int>(h)];
}
std::string_view to_string(WeightedType t) noexcept {
  static constexpr std::string_view k[] = {"takagi_sugeno", "tsukamoto", "automatic"};
  return k[static_cast<int>(t)];
}
std::string_view to_string(Activation::Kind a) noexcept {
  static constexpr std::string_view k[] = {"general", "first",        "last",     "highest",
                                           "lowest",  "proportional", "threshold"};
  return k[static_cast<int>(a)];
}
std::string_view to_string(Activation::Comparison c) noexcept {
  static constexpr std::string_view k[] = {"<", "<=", "==", "!=", ">=", ">"};
  return k[static_cast<int>(c)];
}

}  // namespace fzm::fuzzy
