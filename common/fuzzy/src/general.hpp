#pragma once
// The general path: an interpreter of fuzzylite 6's inference for the models
// the fast path does not take (fast_path_eligible() false). It follows
// fuzzylite's Engine::process step by step: rule blocks in order, each rule's
// activation degree (hedges, AND/OR, propositions on inputs and on outputs
// fired so far), the block's activation method, the consequents' hedges and
// implication, then every output's defuzzifier, default, lock-previous and
// lock-range. Function terms are compiled once with muparser per
// evaluating copy. Private to fzm_fuzzy.

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "fzm/fuzzy/model.hpp"
#include "mf.hpp"

namespace fzm::fuzzy::detail {

// How a term is evaluated.
enum class GKind : unsigned char { Mf, Discrete, Constant, Linear, Function };
// Which of fuzzylite's tsukamoto() a term uses.
enum class TsKind : unsigned char { Membership, Ramp, Sigmoid, SShape, ZShape, Concave };

struct GTerm {
  GKind kind = GKind::Mf;
  TsKind ts = TsKind::Membership;
  Mf mf;
  double height = 1.0;
  double value = 0.0;  // Constant; Ramp: start, end in ts_a, ts_b
  double rep = 0.0;    // Eq. (5) representative value of a set (NaN if none)
  double ts_a = 0, ts_b = 0;
  int index = -1;      // Linear: into General::linears; Function: into formulas; Discrete: into discretes
  bool crisp = false;  // Constant, Linear, Function (fuzzylite's inferType)
};

struct General {
  const Model* model = nullptr;
  std::vector<std::vector<GTerm>> in_terms, out_terms;
  std::vector<Linear> linears;
  std::vector<Discrete> discretes;
  std::vector<std::string> formulas;
  std::vector<std::size_t> block_of_rule;  // effective block of each rule
  std::vector<std::vector<unsigned>> block_rules;
  std::vector<RuleBlock> blocks;  // effective blocks (one implicit when Model::blocks is empty)
  std::vector<double> weight;
  // Per output of Centroid/*OfMaximum without Function terms: term t's
  // membership at sample j, at [t * resolution + j]; else empty.
  std::vector<std::vector<double>> sampled;
  std::size_t max_tokens = 0, max_activated = 0;
};

// Per evaluating copy: values, previous values, the fired terms, the
// Function parsers bound to `vars` (x, then the inputs, then the outputs).
struct GeneralState;
std::shared_ptr<const General> compile_general(const Model& model);
// Owned by the caller; free with destroy_general_state.
GeneralState* make_general_state(const General& g);
GeneralState* clone_general_state(const GeneralState& s);
void destroy_general_state(GeneralState* s) noexcept;
void general_evaluate(const General& g, GeneralState& s, std::span<const double> inputs,
                      std::span<double> outputs);
void general_reset(GeneralState& s) noexcept;

}  // namespace fzm::fuzzy::detail
