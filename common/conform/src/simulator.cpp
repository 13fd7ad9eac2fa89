#include "fzm/conform/roles.hpp"

namespace fzm::conform {

// The simulator's contract (docs/sim.md): not in the kit yet.
std::vector<Clause> simulator_clauses() {
  return {};
}

}  // namespace fzm::conform
