#pragma once
// The compiled form of a Model that Controller evaluates: flat membership
// functions, per-input segments with the terms non-zero on each, dense rule
// tables and rule buckets. compile.cpp builds it (once, may allocate);
// evaluate.cpp reads it (per call, allocates nothing). Private to fzm_fuzzy.

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "fzm/fuzzy/controller.hpp"
#include "fzm/fuzzy/model.hpp"
#include "general.hpp"
#include "mf.hpp"

namespace fzm::fuzzy::detail {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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
  bool table = false;                     // every rule is in a group
  std::shared_ptr<const General> interp;  // set: the general path (nothing else is compiled)
  std::vector<unsigned> general;          // rules evaluated through the buckets
};

// Validates (throws ModelError) and compiles.
std::shared_ptr<const Compiled> compile(Model model, const CompileOptions& options);
// Scratch space for one evaluating copy of a Controller.
Workspace make_workspace(const Compiled& c);

}  // namespace fzm::fuzzy::detail
