// The compiler: a validated Model to the tables evaluate.cpp walks.
#include <algorithm>
#include <cmath>
#include <map>

#include "compiled.hpp"

namespace fzm::fuzzy::detail {

namespace {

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

}  // namespace

std::shared_ptr<const Compiled> compile(Model model, const CompileOptions& options) {
  validate(model);
  auto c = std::make_shared<Compiled>();
  c->model = std::move(model);
  const Model& m = c->model;
  if (!fast_path_eligible(m)) {
    c->interp = compile_general(m);
    return c;
  }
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
  if (c.interp) {
    w.general = GeneralStateHandle(make_general_state(*c.interp));
    return w;
  }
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

GeneralStateHandle::GeneralStateHandle(const GeneralStateHandle& o)
    : s_(o.s_ ? clone_general_state(*o.s_) : nullptr) {}
GeneralStateHandle& GeneralStateHandle::operator=(const GeneralStateHandle& o) {
  if (this != &o) *this = GeneralStateHandle(o);
  return *this;
}
GeneralStateHandle& GeneralStateHandle::operator=(GeneralStateHandle&& o) noexcept {
  if (this != &o) {
    destroy_general_state(s_);
    s_ = o.s_;
    o.s_ = nullptr;
  }
  return *this;
}
GeneralStateHandle::~GeneralStateHandle() {
  destroy_general_state(s_);
}

}  // namespace fzm::fuzzy::detail
