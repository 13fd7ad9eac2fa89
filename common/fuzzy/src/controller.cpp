// Controller: compiled once (compile.cpp), evaluated per call (evaluate.cpp).
#include "fzm/fuzzy/controller.hpp"

#include <algorithm>
#include <limits>

#include "compiled.hpp"

namespace fzm::fuzzy {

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
  return compiled_->model.inputs.size();
}
std::size_t Controller::output_count() const noexcept {
  return compiled_->model.outputs.size();
}
EvalPath Controller::path() const noexcept {
  if (compiled_->interp) return EvalPath::General;
  return compiled_->table ? EvalPath::Table : EvalPath::Rules;
}

void Controller::reset() noexcept {
  std::fill(ws_.previous.begin(), ws_.previous.end(), std::numeric_limits<double>::quiet_NaN());
  if (ws_.general.get()) detail::general_reset(*ws_.general.get());
}

}  // namespace fzm::fuzzy
