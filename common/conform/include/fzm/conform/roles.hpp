#pragma once
// The roles a user may replace, each with its contract's clauses: what
// `fzm conform ROLE` runs (docs/conformance.md). One file of clauses per
// role (navigator.cpp, arm.cpp, planner.cpp, simulator.cpp, logger.cpp).

#include <string>
#include <string_view>
#include <vector>

#include "fzm/conform/clause.hpp"

namespace fzm::conform {

struct Role {
  std::string name;      // what `fzm conform NAME` takes
  std::string program;   // the project's own program that plays it, with its arguments
  std::string contract;  // where the contract is written
  std::vector<Clause> (*clauses)();
};

// Every role, in the order docs/conformance.md lists them.
const std::vector<Role>& roles();
// The role called `name`, or nullptr.
const Role* role_named(std::string_view name);

// Each role's clauses (defined in that role's file).
std::vector<Clause> navigator_clauses();
std::vector<Clause> arm_clauses();
std::vector<Clause> planner_clauses();              // both levels in one program
std::vector<Clause> topological_planner_clauses();  // fzm-planner --level topological
std::vector<Clause> geometric_planner_clauses();    // fzm-planner --level geometric
std::vector<Clause> simulator_clauses();
std::vector<Clause> logger_clauses();

}  // namespace fzm::conform
