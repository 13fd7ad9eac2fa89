#pragma once
/// @file
/// A compiled controller: evaluation without allocation, touching only the
/// rules that can fire.

#include <initializer_list>
#include <memory>
#include <span>
#include <vector>

#include "fzm/fuzzy/model.hpp"

namespace fzm::fuzzy {

namespace detail {
struct Compiled;
struct GeneralState;
// The general path's state (values, fired terms, Function parsers); copies
// are deep.
class GeneralStateHandle {
 public:
  GeneralStateHandle() = default;
  explicit GeneralStateHandle(GeneralState* s) noexcept : s_(s) {}
  GeneralStateHandle(const GeneralStateHandle& o);
  GeneralStateHandle& operator=(const GeneralStateHandle& o);
  GeneralStateHandle(GeneralStateHandle&& o) noexcept : s_(o.s_) { o.s_ = nullptr; }
  GeneralStateHandle& operator=(GeneralStateHandle&& o) noexcept;
  ~GeneralStateHandle();
  GeneralState* get() const noexcept { return s_; }

 private:
  GeneralState* s_ = nullptr;
};
// Scratch space sized once at compile time; evaluate() only indexes into it.
struct Workspace {
  std::vector<double> x, mu, act_mu, prod, sum_wz, sum_w, fire, previous, samples;
  std::vector<unsigned> act_term, act_count, touched_mu, touched_term, sel, idx, cell;
  GeneralStateHandle general;
};
}  // namespace detail

struct CompileOptions {
  /// Rules naming the same set of inputs form a dense table (indexed by the
  /// product of their active terms) unless two of them share a cell. Off: every
  /// rule takes the general rule-list path. Both are exact.
  bool use_table = true;
};

/// Table: every rule is in a dense table. Rules: some (or all) rules are
/// evaluated from the rule list, indexed by one antecedent term each.
/// General: the model uses fuzzylite features beyond the chapter's
/// (fast_path_eligible() is false): an interpreter of fuzzylite 6's
/// semantics, slower, and allocating on the first calls only.
enum class EvalPath { Table, Rules, General };

/// Compiled from a Model. Copies share the immutable compiled model and get
/// their own scratch space: evaluate() is not safe to call concurrently on one
/// object; give each thread its own copy.
class Controller {
 public:
  /// Validates (throws ModelError) and compiles.
  explicit Controller(Model model, CompileOptions options = {});
  Controller(const Controller&);
  Controller& operator=(const Controller&);
  Controller(Controller&&) noexcept;
  Controller& operator=(Controller&&) noexcept;
  ~Controller();

  const Model& model() const noexcept;
  std::size_t input_count() const noexcept;
  std::size_t output_count() const noexcept;
  EvalPath path() const noexcept;

  /// inputs.size() == input_count(), outputs.size() == output_count()
  /// (asserted). Allocates nothing.
  void evaluate(std::span<const double> inputs, std::span<double> outputs);
  /// Single-output convenience. Precondition: output_count() == 1.
  double evaluate(std::span<const double> inputs);
  double evaluate(std::initializer_list<double> inputs) {
    return evaluate(std::span<const double>(inputs.begin(), inputs.size()));
  }

  /// Reference evaluation of every rule with every term (no pruning). Same
  /// results as evaluate() up to summation order; for tests and debugging.
  /// On the general path, the same as evaluate().
  void evaluate_exhaustive(std::span<const double> inputs, std::span<double> outputs);

  /// Forget the previous outputs used by lock_previous.
  void reset() noexcept;

 private:
  std::shared_ptr<const detail::Compiled> compiled_;
  detail::Workspace ws_;
};

}  // namespace fzm::fuzzy
