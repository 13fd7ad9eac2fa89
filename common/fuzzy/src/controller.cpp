#include "fzm/fuzzy/controller.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <map>

#include "mf.hpp"

namespace fzm::fuzzy {
namespace detail {

struct CInput {
  double min = 0, max = 0;
  bool lock = false;
  std::vector<Mf> mf;
  // Sorted finite support ends. Segment s covers [breaks[s-1], breaks[s])
  // (open ends at +-inf); seg_terms[seg_begin[s] .. seg_begin[s+1]) lists the
  // terms whose support touches the closed segment, so a term outside the
  // list is exactly 0 there.
  std::vector<double> breaks;
  std::vector<unsigned> seg_begin, seg_terms;
  unsigned mu_offset = 0;
};

struct COutput {
  double min = 0, max = 0, dx = 0, default_value = 0;
  bool centroid = false, lock_range = false, lock_previous = false;
  int resolution = 0;
  unsigned term_offset = 0;
  std::vector<Mf> mf;
  std::vector<double> value;  // representative / constant value per term
  std::vector<int> linear;    // index into Compiled::linears, or -1
  std::vector<int> sample_lo, sample_hi;
};

struct Compiled {
  Model model;
  std::vector<CInput> in;
  std::vector<COutput> out;
  std::vector<Linear> linears;
  bool product_and = true, product_impl = false;
  unsigned mu_total = 0, out_terms_total = 0, max_terms = 0, max_out_terms = 0;
  // Rules, antecedents sorted by input (the order fuzzylite multiplies in
  // when the rule is written in input order).
  std::vector<unsigned> ante_begin, ante_mu, cons_begin, cons_out, cons_term;
  std::vector<double> weight;
  std::vector<unsigned> bucket_begin, bucket_rules;  // rules keyed by one antecedent's mu index
  // Dense table: cell = sum term_i * stride[i].
  bool table = false;
  std::vector<unsigned> stride;
  std::vector<int> cell_cons;  // cells * outputs, -1: no consequent
  std::vector<double> cell_weight;
};

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void compile_input(const InputVariable& v, CInput& c) {
  c.min = v.min;
  c.max = v.max;
  c.lock = v.lock_range;
  std::vector<Interval> sup;
  for (const Term& t : v.terms) {
    c.mf.push_back(flatten(t.shape));
    sup.push_back(support(t.shape));
    for (double e : {sup.back().lo, sup.back().hi}) {
      if (std::isfinite(e)) c.breaks.push_back(e);
    }
  }
  std::sort(c.breaks.begin(), c.breaks.end());
  c.breaks.erase(std::unique(c.breaks.begin(), c.breaks.end()), c.breaks.end());
  const std::size_t segments = c.breaks.size() + 1;
  const double inf = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < segments; ++s) {
    c.seg_begin.push_back(static_cast<unsigned>(c.seg_terms.size()));
    const double lo = s == 0 ? -inf : c.breaks[s - 1];
    const double hi = s + 1 == segments ? inf : c.breaks[s];
    for (std::size_t t = 0; t < sup.size(); ++t) {
      if (sup[t].lo <= hi && sup[t].hi >= lo) c.seg_terms.push_back(static_cast<unsigned>(t));
    }
  }
  c.seg_begin.push_back(static_cast<unsigned>(c.seg_terms.size()));
}

void compile_output(const OutputVariable& v, EngineKind kind, Compiled& cc, COutput& c) {
  c.min = v.min;
  c.max = v.max;
  c.centroid = v.defuzzifier == Defuzzifier::Centroid;
  c.resolution = v.resolution;
  c.dx = (v.max - v.min) / v.resolution;
  c.default_value = v.default_value;
  c.lock_range = v.lock_range;
  c.lock_previous = v.lock_previous;
  for (std::size_t t = 0; t < v.terms.size(); ++t) {
    const Term& term = v.terms[t];
    c.mf.push_back(flatten(term.shape));
    if (const auto* lin = std::get_if<Linear>(&term.shape)) {
      c.linear.push_back(static_cast<int>(cc.linears.size()));
      cc.linears.push_back(*lin);
      c.value.push_back(kNaN);
    } else {
      c.linear.push_back(-1);
      c.value.push_back(kind == EngineKind::Mamdani && c.centroid ? kNaN : representative_value(v, t));
    }
    int lo = 0, hi = -1;
    if (c.centroid) {
      const Interval s = support(term.shape);
      const double flo = std::isfinite(s.lo) ? std::floor((s.lo - v.min) / c.dx - 0.5) - 1 : 0.0;
      const double fhi = std::isfinite(s.hi) ? std::ceil((s.hi - v.min) / c.dx - 0.5) + 1 : v.resolution;
      lo = static_cast<int>(std::clamp(flo, 0.0, static_cast<double>(v.resolution - 1)));
      hi = static_cast<int>(std::clamp(fhi, -1.0, static_cast<double>(v.resolution - 1)));
      if (fhi < 0 || flo > v.resolution - 1) hi = lo - 1;  // support outside the range: never sampled
    }
    c.sample_lo.push_back(lo);
    c.sample_hi.push_back(hi);
  }
}

void compile_rules(Compiled& c, const CompileOptions& options) {
  const Model& m = c.model;
  std::vector<unsigned> uses(c.mu_total, 0);
  for (const Rule& r : m.rules) {
    std::vector<Antecedent> ante = r.antecedents;
    std::sort(ante.begin(), ante.end(),
              [](const Antecedent& a, const Antecedent& b) { return a.input < b.input; });
    c.ante_begin.push_back(static_cast<unsigned>(c.ante_mu.size()));
    for (const Antecedent& a : ante) {
      const unsigned k = c.in[a.input].mu_offset + static_cast<unsigned>(a.term);
      c.ante_mu.push_back(k);
      ++uses[k];
    }
    c.cons_begin.push_back(static_cast<unsigned>(c.cons_out.size()));
    for (const Consequent& q : r.consequents) {
      c.cons_out.push_back(static_cast<unsigned>(q.output));
      c.cons_term.push_back(static_cast<unsigned>(q.term));
    }
    c.weight.push_back(r.weight);
  }
  c.ante_begin.push_back(static_cast<unsigned>(c.ante_mu.size()));
  c.cons_begin.push_back(static_cast<unsigned>(c.cons_out.size()));

  // Key each rule by its least shared antecedent: a rule is visited only when
  // that term is active, and then it is visited once.
  std::vector<std::vector<unsigned>> buckets(c.mu_total);
  for (unsigned r = 0; r + 1 < c.ante_begin.size(); ++r) {
    unsigned best = c.ante_mu[c.ante_begin[r]];
    for (unsigned j = c.ante_begin[r]; j < c.ante_begin[r + 1]; ++j) {
      if (uses[c.ante_mu[j]] < uses[best]) best = c.ante_mu[j];
    }
    buckets[best].push_back(r);
  }
  for (const auto& b : buckets) {
    c.bucket_begin.push_back(static_cast<unsigned>(c.bucket_rules.size()));
    c.bucket_rules.insert(c.bucket_rules.end(), b.begin(), b.end());
  }
  c.bucket_begin.push_back(static_cast<unsigned>(c.bucket_rules.size()));

  if (!options.use_table) return;
  // Table-shaped: every rule names every input, no two rules share a cell.
  std::size_t cells = 1;
  for (const InputVariable& in : m.inputs) {
    cells *= in.terms.size();
    if (cells > (1u << 22)) return;
  }
  for (const Rule& r : m.rules) {
    if (r.antecedents.size() != m.inputs.size()) return;
  }
  c.stride.assign(m.inputs.size(), 1);
  for (std::size_t i = m.inputs.size(); i-- > 1;) {
    c.stride[i - 1] = c.stride[i] * static_cast<unsigned>(m.inputs[i].terms.size());
  }
  c.cell_cons.assign(cells * m.outputs.size(), -1);
  c.cell_weight.assign(cells, 0.0);
  std::vector<bool> used(cells, false);
  for (const Rule& r : m.rules) {
    std::size_t cell = 0;
    for (const Antecedent& a : r.antecedents) cell += a.term * c.stride[a.input];
    if (used[cell]) {
      c.stride.clear();
      c.cell_cons.clear();
      c.cell_weight.clear();
      return;
    }
    used[cell] = true;
    c.cell_weight[cell] = r.weight;
    for (const Consequent& q : r.consequents) {
      c.cell_cons[cell * m.outputs.size() + q.output] = static_cast<int>(q.term);
    }
  }
  c.table = true;
}

std::shared_ptr<const Compiled> compile(Model model, const CompileOptions& options) {
  validate(model);
  auto c = std::make_shared<Compiled>();
  c->model = std::move(model);
  const Model& m = c->model;
  c->product_and = m.conjunction == Norm::Product;
  c->product_impl = m.implication == Norm::Product;
  c->in.resize(m.inputs.size());
  for (std::size_t i = 0; i < m.inputs.size(); ++i) {
    compile_input(m.inputs[i], c->in[i]);
    c->in[i].mu_offset = c->mu_total;
    c->mu_total += static_cast<unsigned>(m.inputs[i].terms.size());
    c->max_terms = std::max(c->max_terms, static_cast<unsigned>(m.inputs[i].terms.size()));
  }
  c->out.resize(m.outputs.size());
  for (std::size_t o = 0; o < m.outputs.size(); ++o) {
    compile_output(m.outputs[o], m.kind, *c, c->out[o]);
    c->out[o].term_offset = c->out_terms_total;
    c->out_terms_total += static_cast<unsigned>(m.outputs[o].terms.size());
    c->max_out_terms = std::max(c->max_out_terms, static_cast<unsigned>(m.outputs[o].terms.size()));
  }
  compile_rules(*c, options);
  return c;
}

Workspace make_workspace(const Compiled& c) {
  Workspace w;
  const std::size_t n = c.in.size();
  w.x.assign(n, 0.0);
  w.act_term.assign(n * c.max_terms, 0);
  w.act_mu.assign(n * c.max_terms, 0.0);
  w.act_count.assign(n, 0);
  w.mu.assign(c.mu_total, 0.0);
  w.touched_mu.assign(c.mu_total, 0);
  w.sum_wz.assign(c.out.size(), 0.0);
  w.sum_w.assign(c.out.size(), 0.0);
  w.fire.assign(c.out_terms_total, 0.0);
  w.touched_term.assign(c.out_terms_total, 0);
  w.sel.assign(c.max_out_terms, 0);
  w.previous.assign(c.out.size(), kNaN);
  w.idx.assign(n, 0);
  w.prod.assign(n, 0.0);
  w.cell.assign(n, 0);
  return w;
}

// One evaluation's accumulators over the workspace.
class Pass {
 public:
  Pass(const Compiled& c, Workspace& w) : c_(c), w_(w) {
    std::fill(w.sum_wz.begin(), w.sum_wz.end(), 0.0);
    std::fill(w.sum_w.begin(), w.sum_w.end(), 0.0);
  }

  double conj(double a, double b) const { return c_.product_and ? a * b : std::min(a, b); }

  void accumulate(unsigned o, unsigned t, double sigma) {
    const COutput& co = c_.out[o];
    if (co.centroid) {
      const unsigned k = co.term_offset + t;
      if (w_.fire[k] == 0.0) {
        w_.touched_term[touched_++] = k;
        w_.fire[k] = sigma;
      } else if (sigma > w_.fire[k]) {
        w_.fire[k] = sigma;
      }
      return;
    }
    double z = co.value[t];
    if (co.linear[t] >= 0) {
      const Linear& lin = c_.linears[static_cast<std::size_t>(co.linear[t])];
      z = 0.0;
      for (std::size_t i = 0; i < lin.coefficients.size(); ++i) z += lin.coefficients[i] * w_.x[i];
      z += lin.constant;
    }
    w_.sum_wz[o] += sigma * z;
    w_.sum_w[o] += sigma;
  }

  void fire_rule(unsigned r, double sigma) {
    sigma = c_.weight[r] * sigma;
    if (!(sigma > 0.0)) return;
    for (unsigned j = c_.cons_begin[r]; j < c_.cons_begin[r + 1]; ++j)
      accumulate(c_.cons_out[j], c_.cons_term[j], sigma);
  }

  void finish(std::span<double> outputs) {
    for (std::size_t o = 0; o < c_.out.size(); ++o) {
      const COutput& co = c_.out[o];
      double result = kNaN;
      if (co.centroid) {
        result = centroid(co);
      } else if (w_.sum_w[o] > 0.0) {
        result = w_.sum_wz[o] / w_.sum_w[o];
      }
      if (std::isnan(result)) {
        result = co.lock_previous && !std::isnan(w_.previous[o]) ? w_.previous[o] : co.default_value;
      }
      if (co.lock_range && !std::isnan(result)) result = std::clamp(result, co.min, co.max);
      if (std::isfinite(result)) w_.previous[o] = result;
      outputs[o] = result;
    }
    for (unsigned i = 0; i < touched_; ++i) w_.fire[w_.touched_term[i]] = 0.0;
  }

 private:
  // Same samples, same order, same sums as fuzzylite's Centroid; samples
  // where every fired set is 0 add exact zeros there and are skipped here.
  // Rules sharing an output set are merged first: max_r min(s_r, mu) ==
  // min(max_r s_r, mu) and likewise for the (monotone) product.
  double centroid(const COutput& co) {
    unsigned n = 0;
    int lo = co.resolution, hi = -1;
    for (unsigned i = 0; i < touched_; ++i) {
      const unsigned k = w_.touched_term[i];
      if (k < co.term_offset || k >= co.term_offset + co.mf.size()) continue;
      const unsigned t = k - co.term_offset;
      if (co.sample_hi[t] < co.sample_lo[t]) continue;
      w_.sel[n++] = t;
      lo = std::min(lo, co.sample_lo[t]);
      hi = std::max(hi, co.sample_hi[t]);
    }
    if (n == 0) return kNaN;
    double area = 0.0, moment = 0.0;
    for (int i = lo; i <= hi; ++i) {
      const double x = co.min + (i + 0.5) * co.dx;
      double y = 0.0;
      for (unsigned j = 0; j < n; ++j) {
        const unsigned t = w_.sel[j];
        if (i < co.sample_lo[t] || i > co.sample_hi[t]) continue;
        const double m = eval(co.mf[t], x);
        const double s = w_.fire[co.term_offset + t];
        const double g = c_.product_impl ? m * s : std::min(m, s);
        if (g > y) y = g;
      }
      moment += y * x;
      area += y;
    }
    return area > 0.0 ? moment / area : kNaN;
  }

  const Compiled& c_;
  Workspace& w_;
  unsigned touched_ = 0;
};

void fuzzify(const Compiled& c, Workspace& w, std::span<const double> inputs) {
  for (std::size_t i = 0; i < c.in.size(); ++i) {
    const CInput& ci = c.in[i];
    double x = inputs[i];
    if (ci.lock && !std::isnan(x)) x = std::clamp(x, ci.min, ci.max);
    w.x[i] = x;
    unsigned n = 0;
    if (!std::isnan(x)) {
      const auto s = static_cast<std::size_t>(std::upper_bound(ci.breaks.begin(), ci.breaks.end(), x) -
                                              ci.breaks.begin());
      const std::size_t base = i * c.max_terms;
      for (unsigned j = ci.seg_begin[s]; j < ci.seg_begin[s + 1]; ++j) {
        const unsigned t = ci.seg_terms[j];
        const double m = eval(ci.mf[t], x);
        if (m > 0.0) {
          w.act_term[base + n] = t;
          w.act_mu[base + n] = m;
          ++n;
        }
      }
    }
    w.act_count[i] = n;
  }
}

void table_pass(const Compiled& c, Workspace& w, Pass& pass) {
  const unsigned n = static_cast<unsigned>(c.in.size());
  const unsigned outs = static_cast<unsigned>(c.out.size());
  for (unsigned i = 0; i < n; ++i) {
    if (w.act_count[i] == 0) return;
  }
  unsigned k = 0;
  w.idx[0] = 0;
  for (;;) {
    const std::size_t a = std::size_t{k} * c.max_terms + w.idx[k];
    const double m = w.act_mu[a];
    w.prod[k] = k == 0 ? m : pass.conj(w.prod[k - 1], m);
    w.cell[k] = (k == 0 ? 0u : w.cell[k - 1]) + w.act_term[a] * c.stride[k];
    if (k + 1 < n) {
      ++k;
      w.idx[k] = 0;
      continue;
    }
    const unsigned cell = w.cell[k];
    const double sigma = c.cell_weight[cell] * w.prod[k];
    if (sigma > 0.0) {
      for (unsigned o = 0; o < outs; ++o) {
        const int t = c.cell_cons[std::size_t{cell} * outs + o];
        if (t >= 0) pass.accumulate(o, static_cast<unsigned>(t), sigma);
      }
    }
    while (++w.idx[k] >= w.act_count[k]) {
      if (k == 0) return;
      --k;
    }
  }
}

void rules_pass(const Compiled& c, Workspace& w, Pass& pass) {
  unsigned touched = 0;
  for (std::size_t i = 0; i < c.in.size(); ++i) {
    const std::size_t base = i * c.max_terms;
    for (unsigned j = 0; j < w.act_count[i]; ++j) {
      const unsigned k = c.in[i].mu_offset + w.act_term[base + j];
      w.mu[k] = w.act_mu[base + j];
      w.touched_mu[touched++] = k;
    }
  }
  for (unsigned q = 0; q < touched; ++q) {
    const unsigned key = w.touched_mu[q];
    for (unsigned b = c.bucket_begin[key]; b < c.bucket_begin[key + 1]; ++b) {
      const unsigned r = c.bucket_rules[b];
      double sigma = 0.0;
      bool first = true;
      for (unsigned j = c.ante_begin[r]; j < c.ante_begin[r + 1]; ++j) {
        const double m = w.mu[c.ante_mu[j]];
        if (m == 0.0) {
          sigma = 0.0;
          break;
        }
        sigma = first ? m : pass.conj(sigma, m);
        first = false;
      }
      if (sigma > 0.0) pass.fire_rule(r, sigma);
    }
  }
  for (unsigned q = 0; q < touched; ++q) w.mu[w.touched_mu[q]] = 0.0;
}

}  // namespace
}  // namespace detail

Controller::Controller(Model model, CompileOptions options)
    : compiled_(detail::compile(std::move(model), options)), ws_(detail::make_workspace(*compiled_)) {}
Controller::Controller(const Controller&) = default;
Controller& Controller::operator=(const Controller&) = default;
Controller::Controller(Controller&&) noexcept = default;
Controller& Controller::operator=(Controller&&) noexcept = default;
Controller::~Controller() = default;

const Model& Controller::model() const noexcept {
  return compiled_->model;
}
std::size_t Controller::input_count() const noexcept {
  return compiled_->in.size();
}
std::size_t Controller::output_count() const noexcept {
  return compiled_->out.size();
}
EvalPath Controller::path() const noexcept {
  return compiled_->table ? EvalPath::Table : EvalPath::Rules;
}

void Controller::evaluate(std::span<const double> inputs, std::span<double> outputs) {
  const detail::Compiled& c = *compiled_;
  assert(inputs.size() == c.in.size() && outputs.size() == c.out.size());
  detail::fuzzify(c, ws_, inputs);
  detail::Pass pass(c, ws_);
  if (c.table) {
    detail::table_pass(c, ws_, pass);
  } else {
    detail::rules_pass(c, ws_, pass);
  }
  pass.finish(outputs);
}

double Controller::evaluate(std::span<const double> inputs) {
  assert(compiled_->out.size() == 1);
  double out = 0.0;
  evaluate(inputs, std::span<double>(&out, 1));
  return out;
}

void Controller::evaluate_exhaustive(std::span<const double> inputs, std::span<double> outputs) {
  const detail::Compiled& c = *compiled_;
  assert(inputs.size() == c.in.size() && outputs.size() == c.out.size());
  for (std::size_t i = 0; i < c.in.size(); ++i) {
    double x = inputs[i];
    if (c.in[i].lock && !std::isnan(x)) x = std::clamp(x, c.in[i].min, c.in[i].max);
    ws_.x[i] = x;
  }
  detail::Pass pass(c, ws_);
  for (unsigned r = 0; r + 1 < c.ante_begin.size(); ++r) {
    double sigma = 0.0;
    for (unsigned j = c.ante_begin[r]; j < c.ante_begin[r + 1]; ++j) {
      const unsigned k = c.ante_mu[j];
      std::size_t i = 0;
      while (i + 1 < c.in.size() && c.in[i + 1].mu_offset <= k) ++i;
      const double m = detail::eval(c.in[i].mf[k - c.in[i].mu_offset], ws_.x[i]);
      sigma = j == c.ante_begin[r] ? m : pass.conj(sigma, m);
    }
    pass.fire_rule(r, sigma);
  }
  pass.finish(outputs);
}

void Controller::reset() noexcept {
  std::fill(ws_.previous.begin(), ws_.previous.end(), std::numeric_limits<double>::quiet_NaN());
}

}  // namespace fzm::fuzzy
