// fuzzylite 6's FLL language (docs/fuzzy.md): every term type, hedges,
// AND/OR/parentheses, propositions on outputs, several rule blocks, every
// norm, activation method and defuzzifier, locks. What fuzzylite would only
// report when evaluating (a rule needing a missing operator) is refused
// here with the line, as are unknown names.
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

const char* const kTNorms[] = {"Minimum",         "AlgebraicProduct", "BoundedDifference", "DrasticProduct",
                               "EinsteinProduct", "HamacherProduct",  "NilpotentMinimum"};
const char* const kSNorms[] = {"",
                               "Maximum",
                               "AlgebraicSum",
                               "BoundedSum",
                               "DrasticSum",
                               "EinsteinSum",
                               "HamacherSum",
                               "NilpotentMaximum",
                               "NormalizedSum",
                               "UnboundedSum"};
const char* const kDefuzzifiers[] = {"WeightedAverage", "Centroid",         "Bisector",   "SmallestOfMaximum",
                                     "MeanOfMaximum",   "LargestOfMaximum", "WeightedSum"};
const char* const kHedges[] = {"any", "extremely", "not", "seldom", "somewhat", "very"};
const char* const kActivations[] = {"General", "First",        "Last",     "Highest",
                                    "Lowest",  "Proportional", "Threshold"};
const char* const kWeighted[] = {"TakagiSugeno", "Tsukamoto", "Automatic"};

template <std::size_t N>
int index_of(const char* const (&names)[N], const std::string& s) {
  for (std::size_t i = 0; i < N; ++i) {
    if (s == names[i]) return static_cast<int>(i);
  }
  return -1;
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

  Norm tnorm(const std::string& v, const char* what) const {
    if (v == "none" || v.empty()) return Norm::None;
    const int k = index_of(kTNorms, v);
    if (k < 0) fail(std::string(what) + " '" + v + "' is not one of fuzzylite's t-norms");
    return static_cast<Norm>(k);
  }

  SNorm snorm(const std::string& v, const char* what) const {
    if (v == "none" || v.empty()) return SNorm::None;
    const int k = index_of(kSNorms, v);
    if (k <= 0) fail(std::string(what) + " '" + v + "' is not one of fuzzylite's s-norms");
    return static_cast<SNorm>(k);
  }

  Term term(const std::string& value, std::size_t inputs) const {
    const auto w = split(value);
    if (w.size() < 2) fail("term needs a name and a type");
    const std::string& type = w[1];
    Term t{w[0], Constant{0}, {}};
    if (type == "Function") {
      const auto at = value.find("Function");
      t.shape = Function{trim(value.substr(at + 8))};
      if (std::string problem = check_shape(t.shape); !problem.empty())
        fail("term '" + t.name + "': " + problem);
      return t;
    }
    std::vector<double> p;
    for (std::size_t i = 2; i < w.size(); ++i) p.push_back(number(w[i]));
    // fuzzylite appends an optional height to the parameters.
    auto need = [&](std::size_t n) {
      if (p.size() == n + 1) {
        t.height = p.back();
        if (!std::isfinite(t.height)) fail("term '" + w[0] + "': height must be finite");
        p.pop_back();
      }
      if (p.size() != n) fail(type + " takes " + std::to_string(n) + " parameters (and an optional height)");
    };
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
    } else if (type == "ZShape") {
      need(2);
      t.shape = ZShape{p[0], p[1]};
    } else if (type == "SShape") {
      need(2);
      t.shape = SShape{p[0], p[1]};
    } else if (type == "PiShape") {
      need(4);
      t.shape = PiShape{p[0], p[1], p[2], p[3]};
    } else if (type == "Cosine") {
      need(2);
      t.shape = Cosine{p[0], p[1]};
    } else if (type == "Concave") {
      need(2);
      t.shape = Concave{p[0], p[1]};
    } else if (type == "Spike") {
      need(2);
      t.shape = Spike{p[0], p[1]};
    } else if (type == "Binary") {
      need(2);
      t.shape = Binary{p[0], p[1]};
    } else if (type == "SigmoidDifference") {
      need(4);
      t.shape = SigmoidDifference{p[0], p[1], p[2], p[3]};
    } else if (type == "SigmoidProduct") {
      need(4);
      t.shape = SigmoidProduct{p[0], p[1], p[2], p[3]};
    } else if (type == "GaussianProduct") {
      need(4);
      t.shape = GaussianProduct{p[0], p[1], p[2], p[3]};
    } else if (type == "Discrete") {
      if (p.size() % 2 == 1) {
        t.height = p.back();
        p.pop_back();
      }
      if (p.empty()) fail("Discrete takes x y pairs (and an optional height)");
      Discrete d;
      for (std::size_t i = 0; i < p.size(); i += 2) {
        d.x.push_back(p[i]);
        d.y.push_back(p[i + 1]);
      }
      t.shape = d;
    } else if (type == "Constant") {
      if (p.size() != 1) fail("Constant takes 1 parameter");
      t.shape = Constant{p[0]};
    } else if (type == "Linear") {
      // fuzzylite: missing coefficients count as 0; one more is the constant.
      if (p.size() > inputs + 1) fail("Linear has more coefficients than inputs + 1");
      Linear lin{std::vector<double>(inputs, 0.0), 0.0};
      for (std::size_t i = 0; i < p.size(); ++i) (i < inputs ? lin.coefficients[i] : lin.constant) = p[i];
      t.shape = lin;
    } else {
      fail("term type '" + type + "' is not one of fuzzylite's");
    }
    if (std::string problem = check_shape(t.shape); !problem.empty())
      fail("term '" + t.name + "': " + problem);
    return t;
  }

  // Antecedents: fuzzylite's grammar, 'and' binding tighter than 'or', both
  // left-associative, parentheses; propositions "variable is [hedges] term"
  // or "variable is [hedges] any", on inputs or outputs.
  struct Parser {
    const FllReader& r;
    const Model& m;
    const std::vector<std::string>& w;
    std::size_t i;
    std::size_t end;
    std::vector<RuleToken> out;
    int depth = 0;

    void expr_or() {
      expr_and();
      while (i < end && w[i] == "or") {
        ++i;
        expr_and();
        out.push_back({RuleToken::Kind::Or});
      }
    }
    void expr_and() {
      primary();
      while (i < end && w[i] == "and") {
        ++i;
        primary();
        out.push_back({RuleToken::Kind::And});
      }
    }
    void primary() {
      if (i >= end) r.fail("rule: incomplete antecedent");
      if (w[i] == "(") {
        if (++depth > 100) r.fail("rule: parentheses nested deeper than 100");
        ++i;
        expr_or();
        --depth;
        if (i >= end || w[i] != ")") r.fail("rule: missing ')'");
        ++i;
        return;
      }
      RuleToken t;
      const std::string& name = w[i];
      std::size_t v = find_input(m, w[i]);
      if (v == npos) {
        v = find_output(m, w[i]);
        if (v == npos) r.fail("rule: no variable named '" + w[i] + "'");
        t.output = true;
      }
      t.variable = v;
      ++i;
      if (i >= end || w[i] != "is") r.fail("rule: expected 'is' after '" + w[i - 1] + "'");
      ++i;
      const auto& terms = t.output ? m.outputs[v].terms : m.inputs[v].terms;
      for (;;) {
        if (i >= end) r.fail("rule: expected a hedge or a term");
        const int h = index_of(kHedges, w[i]);
        if (h >= 0) {
          t.hedges.push_back(static_cast<Hedge>(h));
          ++i;
          if (t.hedges.back() == Hedge::Any) break;
          continue;
        }
        t.term = find_term(terms, w[i]);
        if (t.term == npos) r.fail("rule: '" + name + "' has no term '" + w[i] + "'");
        ++i;
        break;
      }
      out.push_back(std::move(t));
    }
  };

  void rule(Model& m, const std::string& text, std::size_t block) const {
    std::string spaced;
    for (char c : text) {
      if (c == '(' || c == ')') {
        spaced += ' ';
        spaced += c;
        spaced += ' ';
      } else {
        spaced += c;
      }
    }
    const auto w = split(spaced);
    if (w.empty() || w[0] != "if") fail("rule: expected 'if' in '" + text + "'");
    const auto then = std::find(w.begin(), w.end(), "then");
    if (then == w.end()) fail("rule: expected 'then' in '" + text + "'");
    const auto with = std::find(then, w.end(), "with");
    Parser p{*this, m, w, 1, static_cast<std::size_t>(then - w.begin()), {}};
    p.expr_or();
    if (p.i != p.end) fail("rule: unexpected '" + w[p.i] + "' in the antecedent");
    Rule r;
    r.block = block;
    // AND of plain propositions on distinct inputs, in written order: the
    // chapter's form.
    bool simple = true;
    std::vector<bool> seen(m.inputs.size(), false);
    for (std::size_t k = 0; k < p.out.size(); ++k) {
      const RuleToken& t = p.out[k];
      const bool want_prop = k == 0 || k % 2 == 1;
      if (want_prop != (t.kind == RuleToken::Kind::Proposition)) simple = false;
      if (!want_prop && t.kind != RuleToken::Kind::And) simple = false;
      if (t.kind == RuleToken::Kind::Proposition) {
        if (t.output || !t.hedges.empty() || seen[t.variable]) {
          simple = false;
        } else {
          seen[t.variable] = true;
        }
      }
    }
    if (simple) {
      for (const RuleToken& t : p.out) {
        if (t.kind == RuleToken::Kind::Proposition) r.antecedents.push_back({t.variable, t.term});
      }
    } else {
      r.expression = std::move(p.out);
    }
    std::size_t i = static_cast<std::size_t>(then - w.begin()) + 1;
    const std::size_t cend = static_cast<std::size_t>(with - w.begin());
    for (;;) {
      if (i + 2 > cend) fail("rule: incomplete consequent in '" + text + "'");
      const std::size_t out = find_output(m, w[i]);
      if (out == npos) fail("rule: no output named '" + w[i] + "'");
      ++i;
      if (w[i] != "is") fail("rule: expected 'is' after '" + w[i - 1] + "'");
      ++i;
      Consequent c{out, 0, {}};
      for (;;) {
        if (i >= cend) fail("rule: expected a hedge or a term of '" + m.outputs[out].name + "'");
        const int h = index_of(kHedges, w[i]);
        if (h >= 0 && h != static_cast<int>(Hedge::Any)) {
          c.hedges.push_back(static_cast<Hedge>(h));
          ++i;
          continue;
        }
        c.term = find_term(m.outputs[out].terms, w[i]);
        if (c.term == npos) fail("rule: output '" + m.outputs[out].name + "' has no term '" + w[i] + "'");
        ++i;
        break;
      }
      r.consequents.push_back(std::move(c));
      if (i < cend && w[i] == "and") {
        ++i;
        continue;
      }
      if (i != cend) fail("rule: unexpected '" + w[i] + "' in the consequent");
      break;
    }
    if (with != w.end()) {
      if (with + 2 != w.end()) fail("rule: 'with' takes one weight");
      r.weight = number(*(with + 1));
      if (!std::isfinite(r.weight) || r.weight < 0) fail("rule: weight must be finite and >= 0");
    }
    m.rules.push_back(std::move(r));
  }

  // A count of rules: an integer in [0, 1e6] (a cast of anything else to
  // int would be undefined).
  int rule_count(const std::string& s) const {
    const double v = number(s);
    if (!(v >= 0 && v <= 1e6) || v != std::floor(v))
      fail("'" + s + "' is not a number of rules (0 .. 1000000)");
    return static_cast<int>(v);
  }

  Activation activation(const std::string& value) const {
    const auto w = split(value);
    Activation a;
    if (w.empty() || w[0] == "none") return a;
    const int k = index_of(kActivations, w[0]);
    if (k < 0) fail("activation '" + w[0] + "' is not one of fuzzylite's");
    a.kind = static_cast<Activation::Kind>(k);
    switch (a.kind) {
      case Activation::Kind::First:
      case Activation::Kind::Last:
        if (w.size() == 1) break;
        if (w.size() != 3) fail(w[0] + " takes a number of rules and a threshold");
        a.rules = rule_count(w[1]);
        a.threshold = number(w[2]);
        break;
      case Activation::Kind::Highest:
      case Activation::Kind::Lowest:
        if (w.size() == 1) break;
        if (w.size() != 2) fail(w[0] + " takes a number of rules");
        a.rules = rule_count(w[1]);
        break;
      case Activation::Kind::Threshold: {
        if (w.size() == 1) break;
        if (w.size() != 3) fail("Threshold takes a comparison and a value");
        static const char* const kCmp[] = {"<", "<=", "==", "!=", ">=", ">"};
        const int c = index_of(kCmp, w[1]);
        if (c < 0) fail("Threshold comparison '" + w[1] + "' is not one of < <= == != >= >");
        a.comparison = static_cast<Activation::Comparison>(c);
        a.threshold = number(w[2]);
        break;
      }
      default:
        if (w.size() != 1) fail(w[0] + " takes no parameters");
    }
    return a;
  }

  Model parse(std::string_view text) {
    Model m;
    enum class Section { None, Engine, Input, Output, Rules } section = Section::None;
    std::istringstream in{std::string(text)};
    std::string raw;
    line_ = 0;
    std::vector<std::string> defuzz;
    std::vector<int> defuzz_line;
    // Each term's line, to report one outside its variable's range there
    // (the range may come after the terms).
    std::vector<std::vector<int>> input_term_lines, output_term_lines;
    std::vector<int> rule_lines;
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
        if (!m.outputs.empty() || !m.blocks.empty())
          fail("input variables must come before outputs and rules");
        m.inputs.push_back(InputVariable{value, "", "", 0, 1, false, {}, true});
        input_term_lines.emplace_back();
      } else if (key == "OutputVariable") {
        section = Section::Output;
        if (!m.blocks.empty()) fail("output variables must come before the rule blocks");
        OutputVariable out;
        out.name = value;
        out.aggregation = SNorm::None;
        out.weighted = WeightedType::Automatic;
        m.outputs.push_back(std::move(out));
        output_term_lines.emplace_back();
        defuzz.emplace_back();
        defuzz_line.push_back(0);
      } else if (key == "RuleBlock") {
        section = Section::Rules;
        RuleBlock b;
        b.name = value;
        // fuzzylite's defaults for keys a block leaves out.
        b.conjunction = Norm::None;
        b.disjunction = SNorm::None;
        b.implication = Norm::None;
        m.blocks.push_back(b);
      } else if (key == "description") {
        if (section == Section::Engine || section == Section::None) m.description = value;
        if (section == Section::Input) m.inputs.back().description = value;
        if (section == Section::Output) m.outputs.back().description = value;
        if (section == Section::Rules) m.blocks.back().description = value;
      } else if (key == "enabled") {
        const bool on = boolean(value);
        if (section == Section::Input) m.inputs.back().enabled = on;
        if (section == Section::Output) m.outputs.back().enabled = on;
        if (section == Section::Rules) m.blocks.back().enabled = on;
        if (section == Section::None || section == Section::Engine) fail("unknown key 'enabled'");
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
          Term t = term(value, m.inputs.size());
          auto& terms = is_in ? m.inputs.back().terms : m.outputs.back().terms;
          if (find_term(terms, t.name) != npos) fail("duplicate term '" + t.name + "'");
          if (is_in && !is_membership(t.shape) && !std::holds_alternative<Function>(t.shape))
            fail("inputs take membership functions only");
          terms.push_back(std::move(t));
          (is_in ? input_term_lines : output_term_lines).back().push_back(line_);
        } else if (!is_in && key == "default") {
          m.outputs.back().default_value = number(value);
        } else if (!is_in && (key == "lock-previous" || key == "lock-valid")) {
          m.outputs.back().lock_previous = boolean(value);
        } else if (!is_in && key == "defuzzifier") {
          defuzz.back() = value;
          defuzz_line.back() = line_;
        } else if (!is_in && (key == "aggregation" || key == "accumulation")) {
          m.outputs.back().aggregation = snorm(value, "aggregation");
        } else {
          fail("unknown key '" + key + "'");
        }
      } else if (section == Section::Rules) {
        RuleBlock& b = m.blocks.back();
        if (key == "conjunction") {
          b.conjunction = tnorm(value, "conjunction");
        } else if (key == "disjunction") {
          b.disjunction = snorm(value, "disjunction");
        } else if (key == "implication") {
          b.implication = tnorm(value, "implication");
        } else if (key == "activation") {
          if (index_of(kTNorms, value) >= 0) {
            b.implication = tnorm(value, "implication");  // fuzzylite 5's spelling
          } else {
            b.activation = activation(value);
          }
        } else if (key == "rule") {
          rule(m, value, m.blocks.size() - 1);
          rule_lines.push_back(line_);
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
    m.kind = any_mf && any_crisp ? EngineKind::Hybrid : any_mf ? EngineKind::Mamdani : EngineKind::Sugeno;
    for (std::size_t o = 0; o < m.outputs.size(); ++o) {
      OutputVariable& v = m.outputs[o];
      line_ = defuzz_line[o];
      const auto w = split(defuzz[o]);
      if (w.empty() || w[0] == "none") fail("output '" + v.name + "' needs a defuzzifier");
      const int k = index_of(kDefuzzifiers, w[0]);
      if (k < 0) fail("defuzzifier '" + w[0] + "' is not one of fuzzylite's");
      v.defuzzifier = static_cast<Defuzzifier>(k);
      bool sets = false, crisp = false;
      for (const Term& t : v.terms) (is_membership(t.shape) ? sets : crisp) = true;
      if (is_integral(v.defuzzifier)) {
        v.resolution = 100;  // fuzzylite's default
        if (w.size() > 2) fail(w[0] + " takes one resolution");
        if (w.size() > 1) {
          const double r = number(w[1]);
          if (!(r >= 1 && r <= 1e6) || r != std::floor(r)) fail(w[0] + " resolution must be an integer >= 1");
          v.resolution = static_cast<int>(r);
        }
        if (v.aggregation == SNorm::None) fail(w[0] + " needs an aggregation");
      } else {
        if (w.size() > 2) fail(w[0] + " takes one type");
        v.weighted = WeightedType::Automatic;
        if (w.size() > 1) {
          const int t = index_of(kWeighted, w[1]);
          if (t < 0) fail(w[0] + " type '" + w[1] + "' is not TakagiSugeno, Tsukamoto or Automatic");
          v.weighted = static_cast<WeightedType>(t);
        }
        if (v.weighted == WeightedType::TakagiSugeno && sets)
          fail(w[0] + " TakagiSugeno on membership sets: use Tsukamoto or Automatic");
        // Automatic on one kind of term is that kind's type.
        if (v.weighted == WeightedType::Automatic && !(sets && crisp))
          v.weighted = crisp ? WeightedType::TakagiSugeno : WeightedType::Tsukamoto;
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
    simplify_blocks(m);
    line_ = 0;
    try {
      validate(m);
    } catch (const ModelError& e) {
      // Name the rule's line when the problem is a rule's.
      const std::string what = e.what();
      if (what.rfind("rule ", 0) == 0) {
        const std::size_t r = std::strtoul(what.c_str() + 5, nullptr, 10);
        if (r >= 1 && r <= rule_lines.size()) line_ = rule_lines[r - 1];
      }
      fail(what);
    }
    return m;
  }

  // One enabled block of General activation whose norms the chapter's path
  // has becomes the Model's own conjunction and implication (blocks empty).
  static void simplify_blocks(Model& m) {
    if (m.blocks.size() != 1) return;
    const RuleBlock& b = m.blocks[0];
    auto chapter = [](Norm n) { return n == Norm::Minimum || n == Norm::Product || n == Norm::None; };
    if (!b.enabled || b.activation.kind != Activation::Kind::General || !chapter(b.conjunction) ||
        !chapter(b.implication))
      return;
    for (const Rule& r : m.rules) {
      if (!r.expression.empty()) return;
      if (r.antecedents.size() > 1 && b.conjunction == Norm::None) return;
    }
    for (const OutputVariable& o : m.outputs) {
      if (is_integral(o.defuzzifier) && b.implication == Norm::None) return;
    }
    m.conjunction = b.conjunction == Norm::None ? Norm::Product : b.conjunction;
    m.implication = b.implication == Norm::None ? Norm::Minimum : b.implication;
    m.blocks.clear();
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

std::string fll_shape(const Term& term) {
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
        } else if constexpr (std::is_same_v<T, ZShape>) {
          o << "ZShape " << num(s.start) << ' ' << num(s.end);
        } else if constexpr (std::is_same_v<T, SShape>) {
          o << "SShape " << num(s.start) << ' ' << num(s.end);
        } else if constexpr (std::is_same_v<T, PiShape>) {
          o << "PiShape " << num(s.bottom_left) << ' ' << num(s.top_left) << ' ' << num(s.top_right) << ' '
            << num(s.bottom_right);
        } else if constexpr (std::is_same_v<T, Cosine>) {
          o << "Cosine " << num(s.center) << ' ' << num(s.width);
        } else if constexpr (std::is_same_v<T, Concave>) {
          o << "Concave " << num(s.inflection) << ' ' << num(s.end);
        } else if constexpr (std::is_same_v<T, Spike>) {
          o << "Spike " << num(s.center) << ' ' << num(s.width);
        } else if constexpr (std::is_same_v<T, Binary>) {
          o << "Binary " << num(s.start) << ' ' << num(s.direction);
        } else if constexpr (std::is_same_v<T, SigmoidDifference>) {
          o << "SigmoidDifference " << num(s.left) << ' ' << num(s.rising) << ' ' << num(s.falling) << ' '
            << num(s.right);
        } else if constexpr (std::is_same_v<T, SigmoidProduct>) {
          o << "SigmoidProduct " << num(s.left) << ' ' << num(s.rising) << ' ' << num(s.falling) << ' '
            << num(s.right);
        } else if constexpr (std::is_same_v<T, GaussianProduct>) {
          o << "GaussianProduct " << num(s.mean_a) << ' ' << num(s.sigma_a) << ' ' << num(s.mean_b) << ' '
            << num(s.sigma_b);
        } else if constexpr (std::is_same_v<T, Discrete>) {
          o << "Discrete";
          for (std::size_t i = 0; i < s.x.size(); ++i) o << ' ' << num(s.x[i]) << ' ' << num(s.y[i]);
        } else if constexpr (std::is_same_v<T, Function>) {
          o << "Function " << s.formula;
        } else if constexpr (std::is_same_v<T, Constant>) {
          o << "Constant " << num(s.value);
        } else {
          o << "Linear";
          for (double c : s.coefficients) o << ' ' << num(c);
          o << ' ' << num(s.constant);
        }
      },
      term.shape);
  if (is_membership(term.shape) && term.height != 1.0) o << ' ' << num(term.height);
  return o.str();
}

const char* tnorm_name(Norm n) {
  return n == Norm::None ? "none" : kTNorms[static_cast<int>(n)];
}
const char* snorm_name(SNorm n) {
  return n == SNorm::None ? "none" : kSNorms[static_cast<int>(n)];
}

std::string activation_text(const Activation& a) {
  std::string s = kActivations[static_cast<int>(a.kind)];
  switch (a.kind) {
    case Activation::Kind::First:
    case Activation::Kind::Last:
      s += " " + std::to_string(a.rules) + " " + num(a.threshold);
      break;
    case Activation::Kind::Highest:
    case Activation::Kind::Lowest:
      s += " " + std::to_string(a.rules);
      break;
    case Activation::Kind::Threshold:
      s += " " + std::string(to_string(a.comparison)) + " " + num(a.threshold);
      break;
    default:
      break;
  }
  return s;
}

std::string proposition_text(const Model& m, bool output, std::size_t variable, std::size_t term,
                             const std::vector<Hedge>& hedges) {
  std::string s = (output ? m.outputs[variable].name : m.inputs[variable].name) + " is";
  for (Hedge h : hedges) s += " " + std::string(to_string(h));
  if (hedges.empty() || hedges.back() != Hedge::Any)
    s += " " + (output ? m.outputs[variable].terms[term].name : m.inputs[variable].terms[term].name);
  return s;
}

// The antecedent from postfix tokens, parenthesised where fuzzylite's
// precedence ('and' over 'or', left to right) needs it.
std::string antecedent_text(const Model& m, const Rule& r) {
  if (r.expression.empty()) {
    // Written order is evaluation order for the general path; the fast path
    // sorts by input (the order fuzzylite multiplies in for exported rules).
    std::vector<Antecedent> ante = r.antecedents;
    if (fast_path_eligible(m))
      std::sort(ante.begin(), ante.end(),
                [](const Antecedent& a, const Antecedent& b) { return a.input < b.input; });
    std::string s;
    for (std::size_t i = 0; i < ante.size(); ++i)
      s += (i ? " and " : "") + proposition_text(m, false, ante[i].input, ante[i].term, {});
    return s;
  }
  struct Part {
    std::string text;
    int prec;  // 3 proposition, 2 and, 1 or
  };
  std::vector<Part> st;
  for (const RuleToken& t : r.expression) {
    if (t.kind == RuleToken::Kind::Proposition) {
      st.push_back({proposition_text(m, t.output, t.variable, t.term, t.hedges), 3});
      continue;
    }
    const int prec = t.kind == RuleToken::Kind::And ? 2 : 1;
    Part b = st.back();
    st.pop_back();
    Part a = st.back();
    st.pop_back();
    // Left operand: parenthesise a lower precedence; right: also an equal one.
    const std::string left = a.prec < prec ? "(" + a.text + ")" : a.text;
    const std::string right = b.prec <= prec ? "(" + b.text + ")" : b.text;
    st.push_back({left + (prec == 2 ? " and " : " or ") + right, prec});
  }
  return st.back().text;
}

}  // namespace

std::string to_fll(const Term& term) {
  return term.name + " " + fll_shape(term);
}

Model parse_fll(std::string_view text, const std::string& file) {
  return FllReader(file).parse(text);
}

std::string to_fll(const Model& m) {
  validate(m);
  const bool fast = fast_path_eligible(m);
  std::ostringstream o;
  o << "Engine: " << m.name << '\n';
  if (!m.description.empty()) o << "description: " << one_line(m.description) << '\n';
  for (const InputVariable& v : m.inputs) {
    o << "InputVariable: " << v.name << '\n';
    std::string d = v.description;
    if (!v.units.empty()) d += (d.empty() ? "" : " ") + ("[" + v.units + "]");
    if (!d.empty()) o << "  description: " << one_line(d) << '\n';
    o << "  enabled: " << (v.enabled ? "true" : "false") << "\n  range: " << num(v.min) << ' ' << num(v.max)
      << '\n';
    o << "  lock-range: " << (v.lock_range ? "true" : "false") << '\n';
    for (const Term& t : v.terms) o << "  term: " << t.name << ' ' << fll_shape(t) << '\n';
  }
  bool any_integral = false;
  for (const OutputVariable& v : m.outputs) {
    const bool integral = is_integral(v.defuzzifier);
    any_integral = any_integral || integral;
    // A membership-set output under a Takagi-Sugeno weighted average is
    // Eq. (5): the sets enter only through their representative values.
    const bool eq5 = !integral && v.weighted == WeightedType::TakagiSugeno;
    o << "OutputVariable: " << v.name << '\n';
    std::string d = v.description;
    if (!v.units.empty()) d += (d.empty() ? "" : " ") + ("[" + v.units + "]");
    if (!d.empty()) o << "  description: " << one_line(d) << '\n';
    o << "  enabled: " << (v.enabled ? "true" : "false") << "\n  range: " << num(v.min) << ' ' << num(v.max)
      << '\n';
    o << "  lock-range: " << (v.lock_range ? "true" : "false") << '\n';
    // The fast path's weighted averages do not aggregate; fuzzylite's "none".
    o << "  aggregation: " << (fast && !integral ? "none" : snorm_name(v.aggregation)) << '\n';
    o << "  defuzzifier: " << kDefuzzifiers[static_cast<int>(v.defuzzifier)] << ' '
      << (integral ? std::to_string(v.resolution) : kWeighted[static_cast<int>(v.weighted)]) << '\n';
    o << "  default: " << num(v.default_value) << '\n';
    o << "  lock-previous: " << (v.lock_previous ? "true" : "false") << '\n';
    for (std::size_t t = 0; t < v.terms.size(); ++t) {
      const Term& term = v.terms[t];
      if (eq5 && is_membership(term.shape)) {
        o << "  term: " << term.name << " Constant " << num(representative_value(v, t)) << '\n';
      } else {
        o << "  term: " << term.name << ' ' << fll_shape(term) << '\n';
      }
    }
  }
  std::vector<RuleBlock> blocks = m.blocks;
  if (blocks.empty()) {
    RuleBlock b;
    b.name = "rules";
    b.conjunction = m.conjunction;
    b.disjunction = SNorm::None;
    b.implication = any_integral ? m.implication : Norm::None;
    blocks.push_back(b);
  }
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    const RuleBlock& b = blocks[k];
    o << "RuleBlock: " << b.name << '\n';
    if (!b.description.empty()) o << "  description: " << one_line(b.description) << '\n';
    o << "  enabled: " << (b.enabled ? "true" : "false") << '\n';
    o << "  conjunction: " << tnorm_name(b.conjunction) << '\n';
    o << "  disjunction: " << snorm_name(b.disjunction) << '\n';
    o << "  implication: " << tnorm_name(b.implication) << '\n';
    o << "  activation: " << activation_text(b.activation) << '\n';
    for (const Rule& r : m.rules) {
      if ((m.blocks.empty() ? 0 : r.block) != k) continue;
      o << "  rule: if " << antecedent_text(m, r) << " then ";
      for (std::size_t i = 0; i < r.consequents.size(); ++i) {
        const Consequent& c = r.consequents[i];
        o << (i ? " and " : "") << m.outputs[c.output].name << " is";
        for (Hedge h : c.hedges) o << ' ' << to_string(h);
        o << ' ' << m.outputs[c.output].terms[c.term].name;
      }
      if (r.weight != 1.0) o << " with " << num(r.weight);
      o << '\n';
    }
  }
  return o.str();
}

}  // namespace fzm::fuzzy
