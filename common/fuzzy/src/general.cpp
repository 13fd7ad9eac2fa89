// The general path (general.hpp): fuzzylite 6's Engine::process, with its
// norms, hedges, activation methods and defuzzifiers, over a Model.
#include "general.hpp"

#include <muParser.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace fzm::fuzzy::detail {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// fuzzylite's Op::min/max: a NaN operand yields the other one.
inline double op_min(double a, double b) {
  if (std::isnan(a)) return b;
  if (std::isnan(b)) return a;
  return a < b ? a : b;
}
inline double op_max(double a, double b) {
  if (std::isnan(a)) return b;
  if (std::isnan(b)) return a;
  return a > b ? a : b;
}
inline double bound(double x, double lo, double hi) {
  if (x > hi) return hi;
  if (x < lo) return lo;
  return x;
}

double tnorm(Norm n, double a, double b) {
  switch (n) {
    case Norm::Minimum:
      return op_min(a, b);
    case Norm::Product:
      return a * b;
    case Norm::BoundedDifference:
      return op_max(0.0, a + b - 1.0);
    case Norm::DrasticProduct:
      return op_max(a, b) == 1.0 ? op_min(a, b) : 0.0;
    case Norm::EinsteinProduct:
      return (a * b) / (2.0 - (a + b - a * b));
    case Norm::HamacherProduct:
      return a + b == 0.0 ? 0.0 : (a * b) / (a + b - a * b);
    case Norm::NilpotentMinimum:
      return a + b > 1.0 ? op_min(a, b) : 0.0;
    case Norm::None:
      break;
  }
  return kNan;
}

double snorm(SNorm n, double a, double b) {
  switch (n) {
    case SNorm::Maximum:
      return op_max(a, b);
    case SNorm::AlgebraicSum:
      return a + b - (a * b);
    case SNorm::BoundedSum:
      return op_min(1.0, a + b);
    case SNorm::DrasticSum:
      return op_min(a, b) == 0.0 ? op_max(a, b) : 1.0;
    case SNorm::EinsteinSum:
      return (a + b) / (1.0 + a * b);
    case SNorm::HamacherSum:
      return a * b == 1.0 ? 1.0 : (a + b - 2.0 * a * b) / (1.0 - a * b);
    case SNorm::NilpotentMaximum:
      return a + b < 1.0 ? op_max(a, b) : 1.0;
    case SNorm::NormalizedSum:
      return (a + b) / op_max(1.0, a + b);
    case SNorm::UnboundedSum:
      return a + b;
    case SNorm::None:
      break;
  }
  return kNan;
}

double hedge(Hedge h, double x) {
  switch (h) {
    case Hedge::Any:
      return 1.0;
    case Hedge::Extremely:
      return x <= 0.5 ? 2.0 * x * x : (1.0 - 2.0 * (1.0 - x) * (1.0 - x));
    case Hedge::Not:
      return 1.0 - x;
    case Hedge::Seldom:
      return x <= 0.5 ? std::sqrt(0.5 * x) : (1.0 - std::sqrt(0.5 * (1.0 - x)));
    case Hedge::Somewhat:
      return std::sqrt(x);
    case Hedge::Very:
      return x * x;
  }
  return kNan;
}

// fuzzylite's function names that muparser lacks or names otherwise.
double f_gt(double a, double b) {
  return a > b ? 1.0 : 0.0;
}
double f_ge(double a, double b) {
  return a >= b ? 1.0 : 0.0;
}
double f_eq(double a, double b) {
  return a == b ? 1.0 : 0.0;
}
double f_neq(double a, double b) {
  return a != b ? 1.0 : 0.0;
}
double f_le(double a, double b) {
  return a <= b ? 1.0 : 0.0;
}
double f_lt(double a, double b) {
  return a < b ? 1.0 : 0.0;
}
double f_fabs(double a) {
  return std::fabs(a);
}
double f_ceil(double a) {
  return std::ceil(a);
}
double f_floor(double a) {
  return std::floor(a);
}
double f_round(double x) {
  return (x > 0.0) ? std::floor(x + 0.5) : std::ceil(x - 0.5);
}
double f_log(double a) {
  return std::log(a);
}
double f_log1p(double a) {
  return std::log1p(a);
}
double f_pow(double a, double b) {
  return std::pow(a, b);
}
double f_atan2(double a, double b) {
  return std::atan2(a, b);
}
double f_fmod(double a, double b) {
  return std::fmod(a, b);
}

}  // namespace

struct Fired {
  unsigned term;
  double degree;
  Norm implication;
};

struct GeneralState {
  const General* g = nullptr;
  // vars[0] = x, then the inputs' values, then the outputs' values.
  std::vector<double> vars, previous, degree, stack;
  std::vector<std::vector<Fired>> fired;
  std::vector<unsigned> heap;
  std::vector<std::unique_ptr<mu::Parser>> parsers;

  double* in() { return vars.data() + 1; }
  double* out() { return vars.data() + 1 + g->model->inputs.size(); }
};

namespace {

void bind_parsers(GeneralState& s) {
  const Model& m = *s.g->model;
  s.parsers.clear();
  for (const std::string& formula : s.g->formulas) {
    auto p = std::make_unique<mu::Parser>();
    p->DefineFun("gt", f_gt);
    p->DefineFun("ge", f_ge);
    p->DefineFun("eq", f_eq);
    p->DefineFun("neq", f_neq);
    p->DefineFun("le", f_le);
    p->DefineFun("lt", f_lt);
    p->DefineFun("fabs", f_fabs);
    p->DefineFun("ceil", f_ceil);
    p->DefineFun("floor", f_floor);
    p->DefineFun("round", f_round);
    p->DefineFun("log", f_log);
    p->DefineFun("log1p", f_log1p);
    p->DefineFun("pow", f_pow);
    p->DefineFun("atan2", f_atan2);
    p->DefineFun("fmod", f_fmod);
    p->DefineOprt("%", f_fmod, mu::prMUL_DIV, mu::oaLEFT, true);
    p->DefineVar("x", &s.vars[0]);
    for (std::size_t i = 0; i < m.inputs.size(); ++i) p->DefineVar(m.inputs[i].name, &s.vars[1 + i]);
    for (std::size_t o = 0; o < m.outputs.size(); ++o)
      p->DefineVar(m.outputs[o].name, &s.vars[1 + m.inputs.size() + o]);
    p->SetExpr(formula);
    s.parsers.push_back(std::move(p));
  }
}

// A membership function times its height in fuzzylite's own order of
// operations (the height multiplies the numerator of a ratio): equal to the
// last bit, which discontinuous norms and MeanOfMaximum's plateaus need.
double eval_height(const Mf& f, double h, double x) {
  if (h == 1.0) return eval(f, x);
  switch (f.kind) {
    case MfKind::Trapezoid:
      if (x < f.p0 || x > f.p3) return h * 0.0;
      if (x < f.p1) return h * std::min(1.0, (x - f.p0) / (f.p1 - f.p0));
      if (x <= f.p2) return h * 1.0;
      if (x < f.p3) return h * (f.p3 - x) / (f.p3 - f.p2);
      return h * 0.0;
    case MfKind::Triangle:
      if (x < f.p0 || x > f.p2) return h * 0.0;
      if (x == f.p1) return h * 1.0;
      if (x < f.p1) return h * (x - f.p0) / (f.p1 - f.p0);
      return h * (f.p2 - x) / (f.p2 - f.p1);
    case MfKind::LeftShoulder:  // Ramp mr mcr
      if (x >= f.p1) return h * 0.0;
      if (x <= f.p0) return h * 1.0;
      return h * (f.p1 - x) / (f.p1 - f.p0);
    case MfKind::RightShoulder:  // Ramp ml mcl
      if (x <= f.p0) return h * 0.0;
      if (x >= f.p1) return h * 1.0;
      return h * (x - f.p0) / (f.p1 - f.p0);
    case MfKind::Sigmoid:
      return h * 1.0 / (1.0 + std::exp(-f.p1 * (x - f.p0)));
    case MfKind::PiShape:
      return h * (eval(Mf{MfKind::SShape, f.p0, f.p1, 0, 0}, x)) *
             eval(Mf{MfKind::ZShape, f.p2, f.p3, 0, 0}, x);
    case MfKind::Concave:
      if (f.p0 <= f.p1) {
        if (x < f.p1) return h * (f.p1 - f.p0) / (2.0 * f.p1 - f.p0 - x);
      } else if (x > f.p1) {
        return h * (f.p0 - f.p1) / (f.p0 - 2.0 * f.p1 + x);
      }
      return h * 1.0;
    case MfKind::SigmoidProduct: {
      const double a = 1.0 + std::exp(-f.p1 * (x - f.p0));
      const double b = 1.0 + std::exp(-f.p2 * (x - f.p3));
      return h * 1.0 / (a * b);
    }
    case MfKind::GaussianProduct: {
      double a = 1.0, b = 1.0;
      if (x < f.p0) a = std::exp((-(x - f.p0) * (x - f.p0)) / (2.0 * f.p1 * f.p1));
      if (x > f.p2) b = std::exp((-(x - f.p2) * (x - f.p2)) / (2.0 * f.p3 * f.p3));
      return h * a * b;
    }
    default:
      return h * eval(f, x);
  }
}

// Term::membership in fuzzylite, for the term kinds of the model.
double membership(const General& g, GeneralState& s, const GTerm& t, double x) {
  switch (t.kind) {
    case GKind::Mf:
      if (std::isnan(x)) return kNan;
      return eval_height(t.mf, t.height, x);
    case GKind::Discrete:
      if (std::isnan(x)) return kNan;
      return t.height * discrete_membership(g.discretes[static_cast<std::size_t>(t.index)], x);
    case GKind::Constant:
      return t.value;
    case GKind::Linear: {
      const Linear& lin = g.linears[static_cast<std::size_t>(t.index)];
      double r = 0.0;
      const double* in = s.in();
      for (std::size_t i = 0; i < lin.coefficients.size(); ++i) r += lin.coefficients[i] * in[i];
      return r + lin.constant;
    }
    case GKind::Function:
      s.vars[0] = x;
      return s.parsers[static_cast<std::size_t>(t.index)]->Eval();
  }
  return kNan;
}

// Term::tsukamoto in fuzzylite.
double tsukamoto(const General& g, GeneralState& s, const GTerm& t, double w, double min, double max) {
  switch (t.ts) {
    case TsKind::Ramp:
      return (t.ts_b - t.ts_a) / (1.0 - 0.0) * (w - 0.0) + t.ts_a;
    case TsKind::Sigmoid: {
      const double slope = t.mf.p1, inflection = t.mf.p0;
      if (w == 1.0) return slope >= 0.0 ? max : min;
      if (w == 0.0) return slope >= 0.0 ? min : max;
      return inflection + (std::log(1.0 / w - 1.0) / -slope);
    }
    case TsKind::SShape: {
      const double d = t.mf.p1 - t.mf.p0;
      const double a = t.mf.p0 + std::sqrt(0.5 * w * d * d);
      const double b = t.mf.p1 + std::sqrt(-0.5 * (w - 1.0) * d * d);
      return std::abs(w - membership(g, s, t, a)) < std::abs(w - membership(g, s, t, b)) ? a : b;
    }
    case TsKind::ZShape: {
      const double d = t.mf.p1 - t.mf.p0;
      const double a = t.mf.p0 + std::sqrt(-0.5 * (w - 1.0) * d * d);
      const double b = t.mf.p1 + std::sqrt(0.5 * w * d * d);
      return std::abs(w - membership(g, s, t, a)) < std::abs(w - membership(g, s, t, b)) ? a : b;
    }
    case TsKind::Concave: {
      const double i = t.mf.p0, e = t.mf.p1;
      return (i - e) / membership(g, s, t, w) + 2 * e - i;
    }
    case TsKind::Membership:
      break;
  }
  return membership(g, s, t, w);
}

// Aggregated::activationDegree: the degree an output's term has so far.
double output_degree(const General& g, const GeneralState& s, std::size_t o, std::size_t term) {
  const SNorm agg = g.model->outputs[o].aggregation;
  double r = 0.0;
  for (const Fired& f : s.fired[o]) {
    if (f.term != term) continue;
    r = agg == SNorm::None ? r + f.degree : snorm(agg, r, f.degree);
  }
  return r;
}

double proposition(const General& g, GeneralState& s, const RuleToken& t) {
  const Model& m = *g.model;
  if (!(t.output ? m.outputs[t.variable].enabled : m.inputs[t.variable].enabled)) return 0.0;
  if (!t.hedges.empty() && t.hedges.back() == Hedge::Any) {
    double r = 1.0;
    for (std::size_t k = t.hedges.size() - 1; k-- > 0;) r = hedge(t.hedges[k], r);
    return r;
  }
  double r = t.output ? output_degree(g, s, t.variable, t.term)
                      : membership(g, s, g.in_terms[t.variable][t.term], s.in()[t.variable]);
  for (std::size_t k = t.hedges.size(); k-- > 0;) r = hedge(t.hedges[k], r);
  return r;
}

double antecedent(const General& g, GeneralState& s, const Rule& rule, const RuleBlock& b) {
  if (rule.expression.empty()) {
    double r = 0.0;
    for (std::size_t k = 0; k < rule.antecedents.size(); ++k) {
      const Antecedent& a = rule.antecedents[k];
      const double mu = g.model->inputs[a.input].enabled
                            ? membership(g, s, g.in_terms[a.input][a.term], s.in()[a.input])
                            : 0.0;
      r = k == 0 ? mu : tnorm(b.conjunction, r, mu);
    }
    return r;
  }
  std::size_t top = 0;
  double* st = s.stack.data();
  for (const RuleToken& t : rule.expression) {
    switch (t.kind) {
      case RuleToken::Kind::Proposition:
        st[top++] = proposition(g, s, t);
        break;
      case RuleToken::Kind::And:
        --top;
        st[top - 1] = tnorm(b.conjunction, st[top - 1], st[top]);
        break;
      case RuleToken::Kind::Or:
        --top;
        st[top - 1] = snorm(b.disjunction, st[top - 1], st[top]);
        break;
    }
  }
  return st[0];
}

// Rule::trigger: Consequent::modify (the hedges of one conclusion carry
// over to the next, as in fuzzylite).
void trigger(const General& g, GeneralState& s, unsigned r, const RuleBlock& b) {
  double a = s.degree[r];
  if (!(a > 0.0)) return;
  for (const Consequent& c : g.model->rules[r].consequents) {
    if (!g.model->outputs[c.output].enabled) continue;
    for (std::size_t k = c.hedges.size(); k-- > 0;) a = hedge(c.hedges[k], a);
    s.fired[c.output].push_back({static_cast<unsigned>(c.term), a, b.implication});
  }
}

bool compare(Activation::Comparison c, double a, double v) {
  switch (c) {
    case Activation::Comparison::Less:
      return a < v;
    case Activation::Comparison::LessOrEqual:
      return a <= v;
    case Activation::Comparison::Equal:
      return a == v;
    case Activation::Comparison::NotEqual:
      return a != v;
    case Activation::Comparison::GreaterOrEqual:
      return a >= v;
    case Activation::Comparison::Greater:
      return a > v;
  }
  return false;
}

void activate(const General& g, GeneralState& s, std::size_t bi) {
  const RuleBlock& b = g.blocks[bi];
  const std::vector<unsigned>& rules = g.block_rules[bi];
  const Activation& act = b.activation;
  auto degree = [&](unsigned r) {
    s.degree[r] = g.weight[r] * antecedent(g, s, g.model->rules[r], b);
    return s.degree[r];
  };
  switch (act.kind) {
    case Activation::Kind::General:
      for (unsigned r : rules) {
        degree(r);
        trigger(g, s, r, b);
      }
      return;
    case Activation::Kind::First:
    case Activation::Kind::Last: {
      int fired = 0;
      auto one = [&](unsigned r) {
        const double d = degree(r);
        if (fired < act.rules && d > 0.0 && d >= act.threshold) {
          trigger(g, s, r, b);
          ++fired;
        }
      };
      if (act.kind == Activation::Kind::First) {
        for (unsigned r : rules) one(r);
      } else {
        for (auto it = rules.rbegin(); it != rules.rend(); ++it) one(*it);
      }
      return;
    }
    case Activation::Kind::Highest:
    case Activation::Kind::Lowest: {
      // std::priority_queue's own heap operations, so that ties pop in the
      // same order as in fuzzylite.
      const bool highest = act.kind == Activation::Kind::Highest;
      auto less = [&](unsigned a, unsigned c) {
        return highest ? s.degree[a] < s.degree[c] : s.degree[a] > s.degree[c];
      };
      s.heap.clear();
      for (unsigned r : rules) {
        if (degree(r) > 0.0) {
          s.heap.push_back(r);
          std::push_heap(s.heap.begin(), s.heap.end(), less);
        }
      }
      int fired = 0;
      while (!s.heap.empty() && fired++ < act.rules) {
        const unsigned r = s.heap.front();
        trigger(g, s, r, b);
        std::pop_heap(s.heap.begin(), s.heap.end(), less);
        s.heap.pop_back();
      }
      return;
    }
    case Activation::Kind::Proportional: {
      double sum = 0.0;
      for (unsigned r : rules) sum += degree(r);
      for (unsigned r : rules) {
        s.degree[r] = s.degree[r] / sum;
        trigger(g, s, r, b);
      }
      return;
    }
    case Activation::Kind::Threshold:
      for (unsigned r : rules) {
        if (compare(act.comparison, degree(r), act.threshold)) trigger(g, s, r, b);
      }
      return;
  }
}

// Aggregated::membership.
double aggregated(const General& g, GeneralState& s, std::size_t o, double x) {
  const SNorm agg = g.model->outputs[o].aggregation;
  double mu = 0.0;
  for (const Fired& f : s.fired[o]) {
    const double m = membership(g, s, g.out_terms[o][f.term], x);
    mu = snorm(agg, mu, std::isnan(x) ? kNan : tnorm(f.implication, m, f.degree));
  }
  return mu;
}

// The same at the forward sample j (x = min + (j + 0.5) dx), from the
// memberships sampled at compile time when the output has them.
double aggregated_at(const General& g, GeneralState& s, std::size_t o, int j, double x) {
  const std::vector<double>& sampled = g.sampled[o];
  if (sampled.empty()) return aggregated(g, s, o, x);
  const SNorm agg = g.model->outputs[o].aggregation;
  const std::size_t res = static_cast<std::size_t>(g.model->outputs[o].resolution);
  double mu = 0.0;
  for (const Fired& f : s.fired[o])
    mu = snorm(agg, mu, tnorm(f.implication, sampled[f.term * res + static_cast<std::size_t>(j)], f.degree));
  return mu;
}

double defuzzify(const General& g, GeneralState& s, std::size_t o) {
  const OutputVariable& v = g.model->outputs[o];
  const double min = v.min, max = v.max;
  const int res = v.resolution;
  const double dx = (max - min) / res;
  switch (v.defuzzifier) {
    case Defuzzifier::Centroid: {
      double area = 0, xc = 0;
      for (int i = 0; i < res; ++i) {
        const double x = min + (i + 0.5) * dx;
        const double y = aggregated_at(g, s, o, i, x);
        xc += y * x;
        area += y;
      }
      return xc / area;
    }
    case Defuzzifier::Bisector: {
      int counter = res, left = 0, right = 0;
      double la = 0, ra = 0, xl = min, xr = max;
      while (counter-- > 0) {
        if (la <= ra) {
          xl = min + (left + 0.5) * dx;
          la += aggregated(g, s, o, xl);
          ++left;
        } else {
          xr = max - (right + 0.5) * dx;
          ra += aggregated(g, s, o, xr);
          ++right;
        }
      }
      return (la * xr + ra * xl) / (la + ra);
    }
    case Defuzzifier::SmallestOfMaximum:
    case Defuzzifier::LargestOfMaximum: {
      const bool smallest = v.defuzzifier == Defuzzifier::SmallestOfMaximum;
      double ymax = -1.0, best = smallest ? min : max;
      for (int i = 0; i < res; ++i) {
        const double x = min + (i + 0.5) * dx;
        const double y = aggregated_at(g, s, o, i, x);
        if (smallest ? y > ymax : (y == ymax || y > ymax)) {
          ymax = y;
          best = x;
        }
      }
      return best;
    }
    case Defuzzifier::MeanOfMaximum: {
      double ymax = -1.0, xs = min, xl = max;
      bool plateau = false;
      for (int i = 0; i < res; ++i) {
        const double x = min + (i + 0.5) * dx;
        const double y = aggregated_at(g, s, o, i, x);
        if (y > ymax) {
          ymax = y;
          xs = x;
          xl = x;
          plateau = true;
        } else if (plateau && y == ymax) {
          xl = x;
        } else if (y < ymax) {
          plateau = false;
        }
      }
      return 0.5 * (xl + xs);
    }
    case Defuzzifier::WeightedAverage:
    case Defuzzifier::WeightedSum: {
      const std::vector<Fired>& fired = s.fired[o];
      WeightedType type = v.weighted;
      if (type == WeightedType::Automatic)
        type =
            g.out_terms[o][fired.front().term].crisp ? WeightedType::TakagiSugeno : WeightedType::Tsukamoto;
      double sum = 0, weights = 0;
      for (const Fired& f : fired) {
        const GTerm& t = g.out_terms[o][f.term];
        const double w = f.degree;
        double z = 0;
        if (type == WeightedType::TakagiSugeno) {
          z = t.crisp ? membership(g, s, t, w) : t.rep;  // a set: Eq. (5)
        } else {
          z = tsukamoto(g, s, t, w, min, max);
        }
        sum += w * z;
        weights += w;
      }
      return v.defuzzifier == Defuzzifier::WeightedSum ? sum : sum / weights;
    }
  }
  return kNan;
}

GTerm compile_term(General& g, const OutputVariable* out, const Term& term, std::size_t index) {
  GTerm t;
  t.height = term.height;
  t.mf = flatten(term.shape);
  t.rep = kNan;
  std::visit(
      [&](const auto& sh) {
        using S = std::decay_t<decltype(sh)>;
        if constexpr (std::is_same_v<S, Constant>) {
          t.kind = GKind::Constant;
          t.value = sh.value;
          t.crisp = true;
        } else if constexpr (std::is_same_v<S, Linear>) {
          t.kind = GKind::Linear;
          t.index = static_cast<int>(g.linears.size());
          g.linears.push_back(sh);
          t.crisp = true;
        } else if constexpr (std::is_same_v<S, Function>) {
          t.kind = GKind::Function;
          t.index = static_cast<int>(g.formulas.size());
          g.formulas.push_back(sh.formula);
          t.crisp = true;
        } else if constexpr (std::is_same_v<S, Discrete>) {
          t.kind = GKind::Discrete;
          t.index = static_cast<int>(g.discretes.size());
          g.discretes.push_back(sh);
        } else if constexpr (std::is_same_v<S, RightShoulder>) {
          t.ts = TsKind::Ramp;
          t.ts_a = sh.ml;
          t.ts_b = sh.mcl;
        } else if constexpr (std::is_same_v<S, LeftShoulder>) {
          t.ts = TsKind::Ramp;
          t.ts_a = sh.mr;
          t.ts_b = sh.mcr;
        } else if constexpr (std::is_same_v<S, Sigmoid>) {
          t.ts = TsKind::Sigmoid;
        } else if constexpr (std::is_same_v<S, SShape>) {
          t.ts = TsKind::SShape;
        } else if constexpr (std::is_same_v<S, ZShape>) {
          t.ts = TsKind::ZShape;
        } else if constexpr (std::is_same_v<S, Concave>) {
          t.ts = TsKind::Concave;
        }
      },
      term.shape);
  if (out && !t.crisp) {
    try {
      t.rep = representative_value(*out, index);
    } catch (const ModelError&) {
      t.rep = kNan;
    }
  }
  return t;
}

}  // namespace

std::shared_ptr<const General> compile_general(const Model& m) {
  auto g = std::make_shared<General>();
  g->model = &m;
  for (const InputVariable& in : m.inputs) {
    g->in_terms.emplace_back();
    for (std::size_t t = 0; t < in.terms.size(); ++t)
      g->in_terms.back().push_back(compile_term(*g, nullptr, in.terms[t], t));
  }
  for (const OutputVariable& out : m.outputs) {
    g->out_terms.emplace_back();
    for (std::size_t t = 0; t < out.terms.size(); ++t)
      g->out_terms.back().push_back(compile_term(*g, &out, out.terms[t], t));
  }
  if (m.blocks.empty()) {
    RuleBlock b;
    b.conjunction = m.conjunction;
    b.implication = m.implication;
    g->blocks.push_back(b);
  } else {
    g->blocks = m.blocks;
  }
  g->block_rules.resize(g->blocks.size());
  for (unsigned r = 0; r < m.rules.size(); ++r) {
    const std::size_t b = m.blocks.empty() ? 0 : m.rules[r].block;
    g->block_rules[b].push_back(r);
    g->weight.push_back(m.rules[r].weight);
    g->max_tokens = std::max(g->max_tokens, m.rules[r].expression.size());
  }
  // Every rule may fire once per consequent per evaluation.
  for (const Rule& r : m.rules) g->max_activated += r.consequents.size();
  // A formula muparser cannot parse, or naming an unknown variable, is a
  // model error now rather than at the first evaluation.
  if (!g->formulas.empty()) {
    GeneralState* s = nullptr;
    try {
      s = make_general_state(*g);
      for (auto& p : s->parsers) (void)p->Eval();
    } catch (const mu::Parser::exception_type& e) {
      destroy_general_state(s);
      std::string expr = e.GetExpr();  // muparser appends a space
      while (!expr.empty() && expr.back() == ' ') expr.pop_back();
      throw ModelError("function '" + expr + "': " + e.GetMsg());
    }
    destroy_general_state(s);
  }
  // Sampled defuzzifiers other than Bisector (which also samples from the
  // right end) read each set at the same points every time: sample them
  // once (same function, same points: the same values), unless a Function
  // (which reads the variables) or the size forbids.
  g->sampled.resize(m.outputs.size());
  for (std::size_t o = 0; o < m.outputs.size(); ++o) {
    const OutputVariable& v = m.outputs[o];
    if (!is_integral(v.defuzzifier) || v.defuzzifier == Defuzzifier::Bisector) continue;
    bool function = false;
    for (const GTerm& t : g->out_terms[o]) function = function || t.kind == GKind::Function;
    const std::size_t res = static_cast<std::size_t>(v.resolution);
    if (function || res * v.terms.size() > (std::size_t{1} << 22)) continue;
    const double dx = (v.max - v.min) / v.resolution;
    GeneralState* s = make_general_state(*g);  // no Function: the state is not read
    for (const GTerm& t : g->out_terms[o]) {
      for (std::size_t j = 0; j < res; ++j)
        g->sampled[o].push_back(membership(*g, *s, t, v.min + (static_cast<double>(j) + 0.5) * dx));
    }
    destroy_general_state(s);
  }
  return g;
}

GeneralState* make_general_state(const General& g) {
  auto s = std::make_unique<GeneralState>();
  s->g = &g;
  const Model& m = *g.model;
  s->vars.assign(1 + m.inputs.size() + m.outputs.size(), kNan);
  s->previous.assign(m.outputs.size(), kNan);
  s->degree.assign(m.rules.size(), 0.0);
  s->stack.assign(std::max<std::size_t>(1, g.max_tokens), 0.0);
  s->fired.resize(m.outputs.size());
  for (auto& f : s->fired) f.reserve(g.max_activated);
  s->heap.reserve(m.rules.size());
  bind_parsers(*s);
  return s.release();
}

GeneralState* clone_general_state(const GeneralState& o) {
  GeneralState* s = make_general_state(*o.g);
  // The parsers hold pointers into vars: copy the values, keep the storage.
  std::copy(o.vars.begin(), o.vars.end(), s->vars.begin());
  s->previous = o.previous;
  return s;
}

void destroy_general_state(GeneralState* s) noexcept {
  delete s;
}

void general_reset(GeneralState& s) noexcept {
  std::fill(s.vars.begin(), s.vars.end(), kNan);
  std::fill(s.previous.begin(), s.previous.end(), kNan);
}

void general_evaluate(const General& g, GeneralState& s, std::span<const double> inputs,
                      std::span<double> outputs) {
  const Model& m = *g.model;
  double* in = s.in();
  for (std::size_t i = 0; i < m.inputs.size(); ++i)
    in[i] = m.inputs[i].lock_range ? bound(inputs[i], m.inputs[i].min, m.inputs[i].max) : inputs[i];
  for (auto& f : s.fired) f.clear();
  for (std::size_t b = 0; b < g.blocks.size(); ++b) {
    if (g.blocks[b].enabled) activate(g, s, b);
  }
  double* out = s.out();
  for (std::size_t o = 0; o < m.outputs.size(); ++o) {
    const OutputVariable& v = m.outputs[o];
    if (v.enabled) {
      if (std::isfinite(out[o])) s.previous[o] = out[o];
      double result = kNan;
      if (!s.fired[o].empty()) {
        result = defuzzify(g, s, o);
      } else if (v.lock_previous && !std::isnan(s.previous[o])) {
        result = s.previous[o];
      } else {
        result = v.default_value;
      }
      out[o] = v.lock_range ? bound(result, v.min, v.max) : result;
    }
    outputs[o] = out[o];
  }
}

}  // namespace fzm::fuzzy::detail
