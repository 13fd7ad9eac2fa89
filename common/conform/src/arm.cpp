#include "fzm/conform/roles.hpp"

namespace fzm::conform {

// The arm controller's contract (docs/arm.md): not in the kit yet.
std::vector<Clause> arm_clauses() {
  return {};
}

}  // namespace fzm::conform
