#include "fzm/conform/roles.hpp"

namespace fzm::conform {

// The logger's contract (docs/logger.md): not in the kit yet.
std::vector<Clause> logger_clauses() {
  return {};
}

}  // namespace fzm::conform
