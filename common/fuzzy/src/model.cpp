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
  if (cuts.size() == 2 && vertices(t.shape).empty()) {
    for (int i = 1; i < 4096; ++i) cuts.push_back(output.min + (output.max - output.min) * i / 4096.0);
  }
  std::sort(cuts.begin(), cuts.end());
  const detail::Mf f = detail::flatten(t.shape);
  const double g = 1.0 / std::sqrt(3.0);
  double area = 0, moment = 0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double h = (cuts[i + 1] - cuts[i]) / 2, m = (cuts[i + 1] + cuts[i]) / 2;
    if (h <= 0) continue;
    for (double x : {m - g * h, m + g * h}) {
      const double y = detail::eval(f, x);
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
      if (!is_membership(t.shape))
        fail(what + ", term '" + t.name + "': inputs take membership functions only");
    }
  }
  for (const OutputVariable& out : model.outputs) {
    const std::string what = "output '" + out.name + "'";
    check_variable(what, out.name, out.min, out.max, out.terms, names);
    for (std::size_t i = 0; i < out.terms.size(); ++i) {
      const Term& t = out.terms[i];
      const bool mf = is_membership(t.shape);
      if (model.kind == EngineKind::Mamdani && !mf)
        fail(what + ", term '" + t.name + "': a Mamdani output takes membership functions");
      if (model.kind == EngineKind::Sugeno && mf)
        fail(what + ", term '" + t.name + "': a Sugeno output takes constant or linear terms");
      if (const auto* lin = std::get_if<Linear>(&t.shape);
          lin && lin->coefficients.size() != model.inputs.size())
        fail(what + ", term '" + t.name + "': linear needs one coefficient per input (" +
             std::to_string(model.inputs.size()) + ") plus the constant");
      if (model.kind == EngineKind::Mamdani && out.defuzzifier == Defuzzifier::WeightedAverage)
        (void)representative_value(out, i);
    }
    if (out.defuzzifier == Defuzzifier::Centroid) {
      if (model.kind != EngineKind::Mamdani) fail(what + ": centroid needs a Mamdani controller");
      if (out.resolution < 1 || out.resolution > 1000000) fail(what + ": resolution must be in [1, 1000000]");
    }
  }
  if (model.rules.empty()) fail("the controller has no rules");
  for (std::size_t r = 0; r < model.rules.size(); ++r) {
    const Rule& rule = model.rules[r];
    const std::string what = "rule " + std::to_string(r + 1);
    if (rule.antecedents.empty()) fail(what + ": no antecedent");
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
    }
  }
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
  return kind == EngineKind::Mamdani ? "mamdani" : "sugeno";
}
std::string_view to_string(Norm norm) noexcept {
  return norm == Norm::Minimum ? "minimum" : "product";
}
std::string_view to_string(Defuzzifier d) noexcept {
  return d == Defuzzifier::Centroid ? "centroid" : "weighted_average";
}

}  // namespace fzm::fuzzy
