// The evaluator: fuzzification over the compiled segments, the dense-table
// and rule-bucket passes, defuzzification, and Controller's evaluate calls
// (kept in this file so the passes inline into them as before the split).
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "compiled.hpp"

namespace fzm::fuzzy {
namespace detail {
namespace {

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

void Controller::evaluate(std::span<const double> inputs, std::span<double> outputs) {
  const detail::Compiled& c = *compiled_;
  if (c.interp) {
    assert(inputs.size() == c.model.inputs.size() && outputs.size() == c.model.outputs.size());
    detail::general_evaluate(*c.interp, *ws_.general.get(), inputs, outputs);
    return;
  }
  assert(inputs.size() == c.in.size() && outputs.size() == c.out.size());
  detail::fuzzify(c, ws_, inputs);
  detail::Pass pass(c, ws_);
  if (!c.groups.empty()) detail::table_pass(c, ws_, pass);
  if (!c.general.empty()) detail::rules_pass(c, ws_, pass);
  pass.finish(outputs);
}

double Controller::evaluate(std::span<const double> inputs) {
  assert(output_count() == 1);
  double out = 0.0;
  evaluate(inputs, std::span<double>(&out, 1));
  return out;
}

void Controller::evaluate_exhaustive(std::span<const double> inputs, std::span<double> outputs) {
  const detail::Compiled& c = *compiled_;
  if (c.interp) {
    detail::general_evaluate(*c.interp, *ws_.general.get(), inputs, outputs);
    return;
  }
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

}  // namespace fzm::fuzzy
