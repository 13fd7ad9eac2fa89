#include "fzm/conform/roles.hpp"

namespace fzm::conform {

// The planner's contract (docs/planner.md), per level: not in the kit yet.
std::vector<Clause> planner_clauses() {
  return {};
}
std::vector<Clause> topological_planner_clauses() {
  return {};
}
std::vector<Clause> geometric_planner_clauses() {
  return {};
}

}  // namespace fzm::conform
