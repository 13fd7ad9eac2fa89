#include "fzm/conform/roles.hpp"

namespace fzm::conform {

const std::vector<Role>& roles() {
  static const std::vector<Role> all{
      {"navigator", "fzm-navigator", "docs/navigator.md, \"Contract\"", &navigator_clauses},
      {"arm", "fzm-arm", "docs/arm.md, \"Contract\"", &arm_clauses},
      {"planner", "fzm-planner", "docs/planner.md, \"Each level's contract, for a replacement\"",
       &planner_clauses},
      {"planner-topological", "fzm-planner --level topological",
       "docs/planner.md, \"Each level's contract, for a replacement\"", &topological_planner_clauses},
      {"planner-geometric", "fzm-planner --level geometric",
       "docs/planner.md, \"Each level's contract, for a replacement\"", &geometric_planner_clauses},
      {"simulator", "fzm-sim", "docs/sim.md, \"Topic contract\"", &simulator_clauses},
      {"logger", "fzm-logger", "docs/logger.md, \"Contract\"", &logger_clauses},
  };
  return all;
}

const Role* role_named(std::string_view name) {
  for (const auto& r : roles())
    if (r.name == name) return &r;
  return nullptr;
}

}  // namespace fzm::conform
