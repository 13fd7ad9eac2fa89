#include "fzm/fuzzy/controller.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <map>

#include "mf.hpp"

namespace fzm::fuzzy {
namespace detail {

// The formula branch a membership function takes on an open segment between
// two breakpoints: fuzzification then skips the comparisons. Rise/Fall keep
// eval()'s operands, so the values are bit-identical to eval().
enum class PieceKind : std::uint8_t { One, Rise, Fall, Eval };
struct Piece {
  double a = 0, d = 0;  // Rise: (x - a) / d; Fall: (a - x) / d
  unsigned term = 0;
  PieceKind kind = PieceKind::Eval;
};

struct CInput {
  double min = 0, max = 0;
  bool lock = false;
  std::vector<Mf> mf;
  // Sorted vertices of all piecewise-linear terms (and support ends). Segment
  // s is the open interval (breaks[s-1], breaks[s]) (+-inf at the ends);
  // pieces[seg_begin[s] .. seg_begin[s+1]) are the terms non-zero on it, every
  // other term is exactly 0 there. An input exactly on a breakpoint takes the
  // plain path (eval() of every term).
  std::vector<double> breaks;
  std::vector<unsigned> seg_begin;
  std::vector<Piece> pieces;
  // Uniform grid over [breaks.front(), breaks.back()]: grid[g] is a segment
  // index close to the one of any x in cell g (corrected by a short scan).
  std::vector<unsigned> grid;
  double grid_lo = 0, grid_inv = 0;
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
  // Centroid: x_j = min + (j + 0.5) dx as fuzzylite computes it, and each
  // term's membership there (term t at sampled[t * resolution + j]).
  std::vector<double> xs, sampled;
};

struct Compiled {
  // Single weighted-average output with constant consequents: per-cell value,
  // no per-rule dispatch.
  bool table_constant = false;
  int max_resolution = 0;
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
  // Dense tables: the rules naming one set of inputs, with no two sharing a
  // cell, indexed by cell = sum term(inputs[k]) * stride[k].
  struct Group {
    std::vector<unsigned> inputs, stride;
    std::vector<int> cell_cons;  // cells * outputs, -1: no consequent
    std::vector<double> cell_weight, cell_z;
  };
  std::vector<Group> groups;
  bool table = false;             // every rule is in a group
  std::vector<unsigned> general;  // rules evaluated through the buckets
};

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> vertices(const Mf& f) {
  switch (f.kind) {
    case MfKind::Trapezoid:
      return {f.p0, f.p1, f.p2, f.p3};
    case MfKind::Triangle:
      return {f.p0, f.p1, f.p2};
    case MfKind::LeftShoulder:
    case MfKind::RightShoulder:
    case MfKind::Rectangle:
      return {f.p0, f.p1};
    default:
      return {};
  }
}

// Mirrors eval()'s branches at a point strictly inside a segment; `zero` is
// set when the term is 0 on the whole segment.
Piece piece_at(const Mf& f, unsigned term, double x, bool& zero) {
  zero = false;
  Piece p{0, 0, term, PieceKind::One};
  switch (f.kind) {
    case MfKind::Trapezoid:
      if (x < f.p0 || x > f.p3) break;
      if (x < f.p1) return {f.p0, f.p1 - f.p0, term, PieceKind::Rise};
      if (x <= f.p2) return p;
      if (x < f.p3) return {f.p3, f.p3 - f.p2, term, PieceKind::Fall};
      break;
    case MfKind::Triangle:
      if (x < f.p0 || x > f.p2) break;
      if (x < f.p1) return {f.p0, f.p1 - f.p0, term, PieceKind::Rise};
      return {f.p2, f.p2 - f.p1, term, PieceKind::Fall};
    case MfKind::LeftShoulder:
      if (x <= f.p0) return p;
      if (x >= f.p1) break;
      return {f.p1, f.p1 - f.p0, term, PieceKind::Fall};
    case MfKind::RightShoulder:
      if (x <= f.p0) break;
      if (x >= f.p1) return p;
      return {f.p0, f.p1 - f.p0, term, PieceKind::Rise};
    case MfKind::Rectangle:
      if (x >= f.p0 && x <= f.p1) return p;
      break;
    default:
      return {0, 0, term, PieceKind::Eval};
  }
  zero = true;
  return p;
}

void compile_input(const InputVariable& v, CInput& c) {
  c.min = v.min;
  c.max = v.max;
  c.lock = v.lock_range;
  for (const Term& t : v.terms) {
    c.mf.push_back(flatten(t.shape));
    for (double e : vertices(c.mf.back())) c.breaks.push_back(e);
  }
  std::sort(c.breaks.begin(), c.breaks.end());
  c.breaks.erase(std::unique(c.breaks.begin(), c.breaks.end()), c.breaks.end());
  const std::size_t segments = c.breaks.size() + 1;
  for (std::size_t s = 0; s < segments; ++s) {
    c.seg_begin.push_back(static_cast<unsigned>(c.pieces.size()));
    double probe = 0.0;
    if (!c.breaks.empty()) {
      if (s == 0) {
        probe = c.breaks.front() - 1.0;
      } else if (s + 1 == segments) {
        probe = c.breaks.back() + 1.0;
      } else {
        probe = c.breaks[s - 1] + (c.breaks[s] - c.breaks[s - 1]) / 2;
      }
    }
    for (std::size_t t = 0; t < c.mf.size(); ++t) {
      bool zero = false;
      const Piece p = piece_at(c.mf[t], static_cast<unsigned>(t), probe, zero);
      if (!zero) c.pieces.push_back(p);
    }
  }
  c.seg_begin.push_back(static_cast<unsigned>(c.pieces.size()));
  if (c.breaks.size() >= 2) {
    const std::size_t cells = 4 * c.breaks.size();
    c.grid_lo = c.breaks.front();
    c.grid_inv = static_cast<double>(cells) / (c.breaks.back() - c.breaks.front());
    for (std::size_t g = 0; g < cells; ++g) {
      const double at = c.grid_lo + static_cast<double>(g) / c.grid_inv;
      c.grid.push_back(
          static_cast<unsigned>(std::upper_bound(c.breaks.begin(), c.breaks.end(), at) - c.breaks.begin()));
    }
  }
}

// Number of breakpoints <= x, i.e. the segment whose closure holds x.
inline std::size_t locate(const CInput& c, double x) {
  const std::size_t n = c.breaks.size();
  if (n == 0 || x < c.breaks.front()) return 0;
  if (x >= c.breaks.back()) return n;
  std::size_t s = 1;
  if (!c.grid.empty()) {
    const double g = (x - c.grid_lo) * c.grid_inv;
    s = c.grid[std::min(static_cast<std::size_t>(g), c.grid.size() - 1)];
  }
  while (s < n && c.breaks[s] <= x) ++s;
  while (s > 0 && c.breaks[s - 1] > x) --s;
  return s;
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
  if (c.centroid) {
    for (int j = 0; j < v.resolution; ++j) c.xs.push_back(v.min + (j + 0.5) * c.dx);
    if (c.mf.size() * c.xs.size() <= (std::size_t{1} << 22)) {  // <= 32 MiB; beyond, eval per sample
      for (const Mf& f : c.mf) {
        for (double x : c.xs) c.sampled.push_back(eval(f, x));
      }
    }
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

  // Group rules by the inputs they name; a group becomes a dense table when
  // no two of its rules share a cell.
  std::vector<bool> in_group(m.rules.size(), false);
  if (options.use_table) {
    std::map<std::vector<unsigned>, std::vector<unsigned>> by_inputs;
    for (unsigned r = 0; r < m.rules.size(); ++r) {
      std::vector<unsigned> ins;
      for (const Antecedent& a : m.rules[r].antecedents) ins.push_back(static_cast<unsigned>(a.input));
      std::sort(ins.begin(), ins.end());
      by_inputs[ins].push_back(r);
    }
    for (const auto& [ins, rules] : by_inputs) {
      Compiled::Group g;
      g.inputs = ins;
      g.stride.assign(ins.size(), 1);
      std::size_t cells = 1;
      for (unsigned i : ins) cells *= m.inputs[i].terms.size();
      if (cells > (1u << 22)) continue;
      for (std::size_t k = ins.size(); k-- > 1;) {
        g.stride[k - 1] = g.stride[k] * static_cast<unsigned>(m.inputs[ins[k]].terms.size());
      }
      g.cell_cons.assign(cells * m.outputs.size(), -1);
      g.cell_weight.assign(cells, 0.0);
      std::vector<bool> used(cells, false);
      bool ok = true;
      for (unsigned r : rules) {
        std::size_t cell = 0;
        for (const Antecedent& a : m.rules[r].antecedents) {
          const auto k = static_cast<std::size_t>(std::find(ins.begin(), ins.end(), a.input) - ins.begin());
          cell += a.term * g.stride[k];
        }
        if (used[cell]) {
          ok = false;
          break;
        }
        used[cell] = true;
        g.cell_weight[cell] = m.rules[r].weight;
        for (const Consequent& q : m.rules[r].consequents) {
          g.cell_cons[cell * m.outputs.size() + q.output] = static_cast<int>(q.term);
        }
      }
      if (!ok) continue;
      for (unsigned r : rules) in_group[r] = true;
      c.groups.push_back(std::move(g));
    }
  }
  for (unsigned r = 0; r < m.rules.size(); ++r) {
    if (!in_group[r]) c.general.push_back(r);
  }
  c.table = c.general.empty();

  // Key each general rule by its least shared antecedent: a rule is visited
  // only when that term is active, and then it is visited once.
  std::vector<std::vector<unsigned>> buckets(c.mu_total);
  for (unsigned r : c.general) {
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
  if (c->out.size() == 1 && !c->out[0].centroid && c->linears.empty()) {
    c->table_constant = true;
    for (Compiled::Group& g : c->groups) {
      g.cell_z.assign(g.cell_weight.size(), 0.0);
      for (std::size_t cell = 0; cell < g.cell_z.size(); ++cell) {
        const int t = g.cell_cons[cell];
        if (t >= 0) {
          g.cell_z[cell] = c->out[0].value[static_cast<std::size_t>(t)];
        } else {
          g.cell_weight[cell] = 0.0;
        }
      }
    }
  }
  for (const COutput& o : c->out) {
    if (o.centroid) c->max_resolution = std::max(c->max_resolution, o.resolution);
  }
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
  w.samples.assign(static_cast<std::size_t>(c.max_resolution), 0.0);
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
    int lo = co.resolution, hi = -1;
    double* y = w_.samples.data();
    bool any = false;
    for (unsigned i = 0; i < touched_; ++i) {
      const unsigned k = w_.touched_term[i];
      if (k < co.term_offset || k >= co.term_offset + co.mf.size()) continue;
      const unsigned t = k - co.term_offset;
      const int a = co.sample_lo[t], b = co.sample_hi[t];
      if (b < a) continue;
      // Grow the zeroed window [lo, hi] to cover [a, b].
      if (!any) {
        std::fill(y + a, y + b + 1, 0.0);
        lo = a;
        hi = b;
        any = true;
      } else {
        if (a < lo) std::fill(y + a, y + lo, 0.0), lo = a;
        if (b > hi) std::fill(y + hi + 1, y + b + 1, 0.0), hi = b;
      }
      const double s = w_.fire[k];
      if (co.sampled.empty()) {
        const Mf f = co.mf[t];
        for (int j = a; j <= b; ++j) {
          const double m = eval(f, co.xs[static_cast<std::size_t>(j)]);
          y[j] = std::max(y[j], c_.product_impl ? m * s : std::min(m, s));
        }
        continue;
      }
      const double* mu = co.sampled.data() + std::size_t{t} * static_cast<std::size_t>(co.resolution);
      if (c_.product_impl) {
        for (int j = a; j <= b; ++j) y[j] = std::max(y[j], mu[j] * s);
      } else {
        for (int j = a; j <= b; ++j) y[j] = std::max(y[j], std::min(mu[j], s));
      }
    }
    if (!any) return kNaN;
    double area = 0.0, moment = 0.0;
    for (int j = lo; j <= hi; ++j) {
      moment += y[j] * co.xs[static_cast<std::size_t>(j)];
      area += y[j];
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
    const std::size_t base = i * c.max_terms;
    if (!std::isnan(x)) {
      const std::size_t s = locate(ci, x);
      if (s > 0 && x == ci.breaks[s - 1]) {
        // On a vertex: a vertical side may make a term 1 here and 0 on both
        // sides, so evaluate everything.
        for (unsigned t = 0; t < ci.mf.size(); ++t) {
          const double m = eval(ci.mf[t], x);
          if (m > 0.0) {
            w.act_term[base + n] = t;
            w.act_mu[base + n++] = m;
          }
        }
      } else {
        for (unsigned j = ci.seg_begin[s]; j < ci.seg_begin[s + 1]; ++j) {
          const Piece& p = ci.pieces[j];
          double m = 1.0;
          switch (p.kind) {
            case PieceKind::One:
              break;
            case PieceKind::Rise:
              m = (x - p.a) / p.d;
              break;
            case PieceKind::Fall:
              m = (p.a - x) / p.d;
              break;
            case PieceKind::Eval:
              m = eval(ci.mf[p.term], x);
              if (!(m > 0.0)) continue;
              break;
          }
          w.act_term[base + n] = p.term;
          w.act_mu[base + n++] = m;
        }
      }
    }
    w.act_count[i] = n;
  }
}

// Calls cell(cell_index, conjunction) for every combination of the group's
// active terms, in lexicographic order. Unrolled for 1-3 inputs.
template <class Cell>
void enumerate(const Compiled& c, const Compiled::Group& g, Workspace& w, const Pass& pass, Cell&& cell) {
  const unsigned n = static_cast<unsigned>(g.inputs.size());
  const unsigned* cnt_all = w.act_count.data();
  for (unsigned k = 0; k < n; ++k) {
    if (cnt_all[g.inputs[k]] == 0) return;
  }
  const std::size_t mt = c.max_terms;
  const unsigned* st = g.stride.data();
  const unsigned i0 = g.inputs[0];
  const unsigned* at0 = w.act_term.data() + i0 * mt;
  const double* am0 = w.act_mu.data() + i0 * mt;
  if (n == 1) {
    for (unsigned a = 0; a < cnt_all[i0]; ++a) cell(at0[a] * st[0], am0[a]);
    return;
  }
  const unsigned i1 = g.inputs[1];
  const unsigned* at1 = w.act_term.data() + i1 * mt;
  const double* am1 = w.act_mu.data() + i1 * mt;
  if (n == 2) {
    for (unsigned a = 0; a < cnt_all[i0]; ++a) {
      for (unsigned b = 0; b < cnt_all[i1]; ++b) cell(at0[a] * st[0] + at1[b], pass.conj(am0[a], am1[b]));
    }
    return;
  }
  if (n == 3) {
    const unsigned i2 = g.inputs[2];
    const unsigned* at2 = w.act_term.data() + i2 * mt;
    const double* am2 = w.act_mu.data() + i2 * mt;
    for (unsigned a = 0; a < cnt_all[i0]; ++a) {
      for (unsigned b = 0; b < cnt_all[i1]; ++b) {
        const double ab = pass.conj(am0[a], am1[b]);
        const unsigned cab = at0[a] * st[0] + at1[b] * st[1];
        for (unsigned d = 0; d < cnt_all[i2]; ++d) cell(cab + at2[d], pass.conj(ab, am2[d]));
      }
    }
    return;
  }
  unsigned k = 0;
  w.idx[0] = 0;
  for (;;) {
    const std::size_t a = g.inputs[k] * mt + w.idx[k];
    w.prod[k] = k == 0 ? w.act_mu[a] : pass.conj(w.prod[k - 1], w.act_mu[a]);
    w.cell[k] = (k == 0 ? 0u : w.cell[k - 1]) + w.act_term[a] * st[k];
    if (k + 1 < n) {
      w.idx[++k] = 0;
      continue;
    }
    cell(w.cell[k], w.prod[k]);
    while (++w.idx[k] >= cnt_all[g.inputs[k]]) {
      if (k == 0) return;
      --k;
    }
  }
}

void table_pass(const Compiled& c, Workspace& w, Pass& pass) {
  if (c.table_constant) {
    // Empty cells have weight 0 and value 0: adding their exact zeros keeps
    // the loop free of branches.
    double swz = 0.0, sw = 0.0;
    for (const Compiled::Group& g : c.groups) {
      enumerate(c, g, w, pass, [&](unsigned cell, double m) {
        const double sigma = g.cell_weight[cell] * m;
        swz += sigma * g.cell_z[cell];
        sw += sigma;
      });
    }
    w.sum_wz[0] += swz;
    w.sum_w[0] += sw;
    return;
  }
  const unsigned outs = static_cast<unsigned>(c.out.size());
  for (const Compiled::Group& g : c.groups) {
    enumerate(c, g, w, pass, [&](unsigned cell, double m) {
      const double sigma = g.cell_weight[cell] * m;
      if (!(sigma > 0.0)) return;
      for (unsigned o = 0; o < outs; ++o) {
        const int t = g.cell_cons[std::size_t{cell} * outs + o];
        if (t >= 0) pass.accumulate(o, static_cast<unsigned>(t), sigma);
      }
    });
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
  if (!c.groups.empty()) detail::table_pass(c, ws_, pass);
  if (!c.general.empty()) detail::rules_pass(c, ws_, pass);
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
