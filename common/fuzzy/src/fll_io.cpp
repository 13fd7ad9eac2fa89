// fuzzylite's FLL language, for the features the engine has: AND rules with
// weights, the terms of term.hpp, Centroid (Maximum aggregation) and
// WeightedAverage (Takagi-Sugeno) defuzzifiers. Anything else is refused
// with the line that uses it, rather than approximated.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "fzm/fuzzy/io.hpp"

namespace fzm::fuzzy {
namespace {

std::vector<std::string> split(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

class FllReader {
 public:
  explicit FllReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& problem) const { throw LoadError(file_, line_, 1, problem); }

  double number(const std::string& s) const {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0') fail("'" + s + "' is not a number");
    return v;
  }

  bool boolean(const std::string& s) const {
    if (s == "true") return true;
    if (s == "false") return false;
    fail("expected true or false, got '" + s + "'");
  }

  Term term(const std::vector<std::string>& w, std::size_t inputs) const {
    if (w.size() < 2) fail("term needs a name and a type");
    std::vector<double> p;
    for (std::size_t i = 2; i < w.size(); ++i) p.push_back(number(w[i]));
    const std::string& type = w[1];
    auto need = [&](std::size_t n) {
      // fuzzylite appends an optional height; only the default 1 is supported.
      if (p.size() == n + 1) {
        if (p.back() != 1.0) fail("term '" + w[0] + "': heights other than 1 are not supported");
        p.pop_back();
      }
      if (p.size() != n) fail(type + " takes " + std::to_string(n) + " parameters");
    };
    Term t{w[0], Constant{0}, {}};
    if (type == "Triangle") {
      need(3);
      t.shape = Triangle{p[0], p[1], p[2]};
    } else if (type == "Trapezoid") {
      need(4);
      t.shape = Trapezoid{p[0], p[1], p[2], p[3]};
    } else if (type == "Ramp") {
      need(2);
      if (p[0] == p[1]) fail("Ramp needs start != end");
      t.shape = p[0] < p[1] ? Shape{RightShoulder{p[0], p[1]}} : Shape{LeftShoulder{p[1], p[0]}};
    } else if (type == "Rectangle") {
      need(2);
      t.shape = Rectangle{p[0], p[1]};
    } else if (type == "Gaussian") {
      need(2);
      t.shape = Gaussian{p[0], p[1]};
    } else if (type == "Bell") {
      need(3);
      t.shape = Bell{p[0], p[1], p[2]};
    } else if (type == "Sigmoid") {
      need(2);
      t.shape = Sigmoid{p[0], p[1]};
    } else if (type == "Constant") {
      need(1);
      t.shape = Constant{p[0]};
    } else if (type == "Linear") {
      // fuzzylite: missing coefficients count as 0; one more is the constant.
      if (p.size() > inputs + 1) fail("Linear has more coefficients than inputs + 1");
      Linear lin{std::vector<double>(inputs, 0.0), 0.0};
      for (std::size_t i = 0; i < p.size(); ++i) (i < inputs ? lin.coefficients[i] : lin.constant) = p[i];
      t.shape = lin;
    } else {
      fail("term type '" + type + "' is not supported");
    }
    if (std::string problem = check_shape(t.shape); !problem.empty())
      fail("term '" + t.name + "': " + problem);
    return t;
  }

  void rule(Model& m, const std::string& text) const {
    const auto w = split(text);
    std::size_t i = 0;
    auto expect = [&](const char* word) {
      if (i >= w.size() || w[i] != word) fail(std::string("rule: expected '") + word + "' in '" + text + "'");
      ++i;
    };
    auto refuse = [&](const std::string& word) {
      static const char* const kUnsupported[] = {"or",     "not", "very", "somewhat", "extremely",
                                                 "seldom", "any", "(",    ")"};
      for (const char* u : kUnsupported) {
        if (word == u || word.find_first_of("()") != std::string::npos)
          fail("rule: '" + word + "' is not supported (AND rules without hedges only)");
      }
    };
    Rule r;
    expect("if");
    for (;;) {
      if (i + 2 >= w.size()) fail("rule: incomplete proposition in '" + text + "'");
      refuse(w[i]);
      const std::size_t in = find_input(m, w[i]);
      if (in == npos) fail("rule: no input named '" + w[i] + "'");
      ++i;
      expect("is");
      refuse(w[i]);
      const std::size_t t = find_term(m.inputs[in].terms, w[i]);
      if (t == npos) fail("rule: input '" + m.inputs[in].name + "' has no term '" + w[i] + "'");
      for (const Antecedent& a : r.antecedents) {
        if (a.input == in) fail("rule: input '" + w[i - 2] + "' appears twice");
      }
      r.antecedents.push_back({in, t});
      ++i;
      if (i < w.size() && w[i] == "and") {
        ++i;
        continue;
      }
      if (i < w.size()) refuse(w[i]);
      expect("then");
      break;
    }
    for (;;) {
      if (i + 2 >= w.size()) fail("rule: incomplete consequent in '" + text + "'");
      refuse(w[i]);
      const std::size_t out = find_output(m, w[i]);
      if (out == npos) fail("rule: no output named '" + w[i] + "'");
      ++i;
      expect("is");
      refuse(w[i]);
      const std::size_t t = find_term(m.outputs[out].terms, w[i]);
      if (t == npos) fail("rule: output '" + m.outputs[out].name + "' has no term '" + w[i] + "'");
      r.consequents.push_back({out, t});
      ++i;
      if (i < w.size() && w[i] == "and") {
        ++i;
        continue;
      }
      break;
    }
    if (i < w.size()) {
      expect("with");
      if (i + 1 != w.size()) fail("rule: 'with' takes one weight");
      r.weight = number(w[i]);
      if (!std::isfinite(r.weight) || r.weight < 0) fail("rule: weight must be finite and >= 0");
    }
    m.rules.push_back(std::move(r));
  }

  Model parse(std::string_view text) {
    Model m;
    enum class Section { None, Engine, Input, Output, Rules } section = Section::None;
    bool blocks = false, have_conj = false, have_impl = false;
    std::istringstream in{std::string(text)};
    std::string raw;
    line_ = 0;
    std::vector<std::string> defuzz(0), aggregation(0);
    std::vector<int> defuzz_line, aggregation_line;
    // Each term's line, to report one outside its variable's range there
    // (the range may come after the terms).
    std::vector<std::vector<int>> input_term_lines, output_term_lines;
    while (std::getline(in, raw)) {
      ++line_;
      if (const auto hash = raw.find('#'); hash != std::string::npos) raw.erase(hash);
      const std::string line = trim(raw);
      if (line.empty()) continue;
      const auto colon = line.find(':');
      if (colon == std::string::npos) fail("expected 'key: value'");
      const std::string key = trim(line.substr(0, colon));
      const std::string value = trim(line.substr(colon + 1));
      if (key == "Engine") {
        section = Section::Engine;
        m.name = value;
      } else if (key == "InputVariable") {
        section = Section::Input;
        if (!m.outputs.empty() || blocks) fail("input variables must come before outputs and rules");
        m.inputs.push_back(InputVariable{value, "", "", 0, 1, false, {}});
        input_term_lines.emplace_back();
      } else if (key == "OutputVariable") {
        section = Section::Output;
        if (blocks) fail("output variables must come before the rule block");
        OutputVariable out;
        out.name = value;
        m.outputs.push_back(std::move(out));
        output_term_lines.emplace_back();
        defuzz.emplace_back();
        aggregation.emplace_back();
        defuzz_line.push_back(0);
        aggregation_line.push_back(0);
      } else if (key == "RuleBlock") {
        if (blocks) fail("only one rule block is supported");
        blocks = true;
        section = Section::Rules;
      } else if (key == "description") {
        if (section == Section::Engine || section == Section::None) m.description = value;
        if (section == Section::Input) m.inputs.back().description = value;
        if (section == Section::Output) m.outputs.back().description = value;
      } else if (key == "enabled") {
        if (!boolean(value)) fail("disabled variables and rule blocks are not supported");
      } else if (section == Section::Input || section == Section::Output) {
        const bool is_in = section == Section::Input;
        if (key == "range") {
          const auto w = split(value);
          if (w.size() != 2) fail("range takes two numbers");
          const double lo = number(w[0]), hi = number(w[1]);
          if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi))
            fail("range must be finite with min < max");
          (is_in ? m.inputs.back().min : m.outputs.back().min) = lo;
          (is_in ? m.inputs.back().max : m.outputs.back().max) = hi;
        } else if (key == "lock-range") {
          (is_in ? m.inputs.back().lock_range : m.outputs.back().lock_range) = boolean(value);
        } else if (key == "term") {
          Term t = term(split(value), m.inputs.size());
          auto& terms = is_in ? m.inputs.back().terms : m.outputs.back().terms;
          if (find_term(terms, t.name) != npos) fail("duplicate term '" + t.name + "'");
          if (is_in && !is_membership(t.shape)) fail("inputs take membership functions only");
          terms.push_back(std::move(t));
          (is_in ? input_term_lines : output_term_lines).back().push_back(line_);
        } else if (!is_in && key == "default") {
          m.outputs.back().default_value = number(value);
        } else if (!is_in && (key == "lock-previous" || key == "lock-valid")) {
          m.outputs.back().lock_previous = boolean(value);
        } else if (!is_in && key == "defuzzifier") {
          defuzz.back() = value;
          defuzz_line.back() = line_;
        } else if (!is_in && key == "aggregation") {
          aggregation.back() = value;
          aggregation_line.back() = line_;
        } else {
          fail("unknown key '" + key + "'");
        }
      } else if (section == Section::Rules) {
        if (key == "conjunction") {
          have_conj = value != "none";
          if (value == "AlgebraicProduct") {
            m.conjunction = Norm::Product;
          } else if (value == "Minimum") {
            m.conjunction = Norm::Minimum;
          } else if (value != "none") {
            fail("conjunction '" + value + "' is not supported (AlgebraicProduct, Minimum)");
          }
        } else if (key == "disjunction") {
          // Only used by OR rules, which are refused.
        } else if (key == "implication") {
          have_impl = value != "none";
          if (value == "AlgebraicProduct") {
            m.implication = Norm::Product;
          } else if (value == "Minimum") {
            m.implication = Norm::Minimum;
          } else if (value != "none") {
            fail("implication '" + value + "' is not supported (AlgebraicProduct, Minimum)");
          }
        } else if (key == "activation") {
          if (value != "General" && value != "none" && !value.empty())
            fail("activation '" + value + "' is not supported (General)");
        } else if (key == "rule") {
          rule(m, value);
          if (m.rules.back().antecedents.size() > 1 && !have_conj)
            fail("rule uses 'and' but conjunction is none");
        } else {
          fail("unknown key '" + key + "'");
        }
      } else {
        fail("unknown key '" + key + "'");
      }
    }
    // The engine kind follows the output terms, as in fuzzylite.
    bool any_mf = false, any_crisp = false;
    for (const OutputVariable& o : m.outputs) {
      for (const Term& t : o.terms) (is_membership(t.shape) ? any_mf : any_crisp) = true;
    }
    if (any_mf && any_crisp) {
      line_ = 0;
      fail("outputs mix membership sets and Constant/Linear terms; use one engine kind");
    }
    m.kind = any_mf ? EngineKind::Mamdani : EngineKind::Sugeno;
    for (std::size_t o = 0; o < m.outputs.size(); ++o) {
      line_ = defuzz_line[o];
      const auto w = split(defuzz[o]);
      if (w.empty() || w[0] == "none") fail("output '" + m.outputs[o].name + "' needs a defuzzifier");
      if (w[0] == "Centroid") {
        if (m.kind != EngineKind::Mamdani) fail("Centroid needs membership-set output terms");
        m.outputs[o].defuzzifier = Defuzzifier::Centroid;
        m.outputs[o].resolution = 100;  // fuzzylite's default
        if (w.size() > 1) {
          const double r = number(w[1]);
          if (!(r >= 1 && r <= 1e6) || r != std::floor(r))
            fail("Centroid resolution must be an integer >= 1");
          m.outputs[o].resolution = static_cast<int>(r);
        }
        line_ = aggregation_line[o];
        if (aggregation[o] != "Maximum") fail("Centroid outputs need aggregation: Maximum");
        if (!have_impl) fail("Centroid outputs need an implication (Minimum or AlgebraicProduct)");
      } else if (w[0] == "WeightedAverage") {
        if (m.kind == EngineKind::Mamdani)
          fail(
              "WeightedAverage on membership sets is Tsukamoto inference in fuzzylite, which is not "
              "supported");
        if (w.size() > 1 && w[1] != "TakagiSugeno" && w[1] != "Automatic")
          fail("WeightedAverage type '" + w[1] + "' is not supported");
        m.outputs[o].defuzzifier = Defuzzifier::WeightedAverage;
      } else {
        fail("defuzzifier '" + w[0] + "' is not supported (Centroid, WeightedAverage)");
      }
    }
    auto fit = [&](const std::vector<Term>& terms, const std::vector<int>& lines, double min, double max) {
      for (std::size_t k = 0; k < terms.size(); ++k) {
        if (std::string problem = term_range_problem(terms[k], min, max); !problem.empty()) {
          line_ = lines[k];
          fail("term '" + terms[k].name + "': " + problem);
        }
      }
    };
    for (std::size_t i = 0; i < m.inputs.size(); ++i)
      fit(m.inputs[i].terms, input_term_lines[i], m.inputs[i].min, m.inputs[i].max);
    for (std::size_t o = 0; o < m.outputs.size(); ++o)
      fit(m.outputs[o].terms, output_term_lines[o], m.outputs[o].min, m.outputs[o].max);
    line_ = 0;
    try {
      validate(m);
    } catch (const ModelError& e) {
      fail(e.what());
    }
    return m;
  }

 private:
  std::string file_;
  int line_ = 0;
};

std::string num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string one_line(const std::string& s) {
  std::string out = s;
  for (char& c : out) {
    if (c == '\n' || c == '\r' || c == '#') c = ' ';
  }
  return trim(out);
}

std::string fll_shape(const Shape& shape) {
  std::ostringstream o;
  std::visit(
      [&](const auto& s) {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Trapezoid>) {
          o << "Trapezoid " << num(s.ml) << ' ' << num(s.mcl) << ' ' << num(s.mcr) << ' ' << num(s.mr);
        } else if constexpr (std::is_same_v<T, Triangle>) {
          o << "Triangle " << num(s.a) << ' ' << num(s.b) << ' ' << num(s.c);
        } else if constexpr (std::is_same_v<T, LeftShoulder>) {
          o << "Ramp " << num(s.mr) << ' ' << num(s.mcr);
        } else if constexpr (std::is_same_v<T, RightShoulder>) {
          o << "Ramp " << num(s.ml) << ' ' << num(s.mcl);
        } else if constexpr (std::is_same_v<T, Rectangle>) {
          o << "Rectangle " << num(s.start) << ' ' << num(s.end);
        } else if constexpr (std::is_same_v<T, Gaussian>) {
          o << "Gaussian " << num(s.mean) << ' ' << num(s.sigma);
        } else if constexpr (std::is_same_v<T, Bell>) {
          o << "Bell " << num(s.center) << ' ' << num(s.width) << ' ' << num(s.slope);
        } else if constexpr (std::is_same_v<T, Sigmoid>) {
          o << "Sigmoid " << num(s.inflection) << ' ' << num(s.slope);
        } else if constexpr (std::is_same_v<T, Constant>) {
          o << "Constant " << num(s.value);
        } else {
          o << "Linear";
          for (double c : s.coefficients) o << ' ' << num(c);
          o << ' ' << num(s.constant);
        }
      },
      shape);
  return o.str();
}

}  // namespace

Model parse_fll(std::string_view text, const std::string& file) {
  return FllReader(file).parse(text);
}

std::string to_fll(const Model& m) {
  validate(m);
  std::ostringstream o;
  o << "Engine: " << m.name << '\n';
  if (!m.description.empty()) o << "description: " << one_line(m.description) << '\n';
  for (const InputVariable& v : m.inputs) {
    o << "InputVariable: " << v.name << '\n';
    std::string d = v.description;
    if (!v.units.empty()) d += (d.empty() ? "" : " ") + ("[" + v.units + "]");
    if (!d.empty()) o << "  description: " << one_line(d) << '\n';
    o << "  enabled: true\n  range: " << num(v.min) << ' ' << num(v.max) << '\n';
    o << "  lock-range: " << (v.lock_range ? "true" : "false") << '\n';
    for (const Term& t : v.terms) o << "  term: " << t.name << ' ' << fll_shape(t.shape) << '\n';
  }
  bool any_centroid = false;
  for (const OutputVariable& v : m.outputs) {
    const bool centroid = v.defuzzifier == Defuzzifier::Centroid;
    any_centroid = any_centroid || centroid;
    o << "OutputVariable: " << v.name << '\n';
    std::string d = v.description;
    if (!v.units.empty()) d += (d.empty() ? "" : " ") + ("[" + v.units + "]");
    if (!d.empty()) o << "  description: " << one_line(d) << '\n';
    o << "  enabled: true\n  range: " << num(v.min) << ' ' << num(v.max) << '\n';
    o << "  lock-range: " << (v.lock_range ? "true" : "false") << '\n';
    o << "  aggregation: " << (centroid ? "Maximum" : "none") << '\n';
    o << "  defuzzifier: "
      << (centroid ? "Centroid " + std::to_string(v.resolution) : "WeightedAverage TakagiSugeno") << '\n';
    o << "  default: " << num(v.default_value) << '\n';
    o << "  lock-previous: " << (v.lock_previous ? "true" : "false") << '\n';
    for (std::size_t t = 0; t < v.terms.size(); ++t) {
      const Term& term = v.terms[t];
      if (!centroid && is_membership(term.shape)) {
        // Eq. (5): the set enters only through its representative value.
        o << "  term: " << term.name << " Constant " << num(representative_value(v, t)) << '\n';
      } else {
        o << "  term: " << term.name << ' ' << fll_shape(term.shape) << '\n';
      }
    }
  }
  o << "RuleBlock: rules\n  enabled: true\n";
  o << "  conjunction: " << (m.conjunction == Norm::Product ? "AlgebraicProduct" : "Minimum") << '\n';
  o << "  disjunction: none\n";
  o << "  implication: "
    << (any_centroid ? (m.implication == Norm::Product ? "AlgebraicProduct" : "Minimum") : "none") << '\n';
  o << "  activation: General\n";
  for (const Rule& r : m.rules) {
    std::vector<Antecedent> ante = r.antecedents;
    std::sort(ante.begin(), ante.end(),
              [](const Antecedent& a, const Antecedent& b) { return a.input < b.input; });
    o << "  rule: if ";
    for (std::size_t i = 0; i < ante.size(); ++i) {
      o << (i ? " and " : "") << m.inputs[ante[i].input].name << " is "
        << m.inputs[ante[i].input].terms[ante[i].term].name;
    }
    o << " then ";
    for (std::size_t i = 0; i < r.consequents.size(); ++i) {
      const Consequent& c = r.consequents[i];
      o << (i ? " and " : "") << m.outputs[c.output].name << " is " << m.outputs[c.output].terms[c.term].name;
    }
    if (r.weight != 1.0) o << " with " << num(r.weight);
    o << '\n';
  }
  return o.str();
}

}  // namespace fzm::fuzzy
