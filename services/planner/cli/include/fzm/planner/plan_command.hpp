#pragma once
// `fzm plan`: prints a topological plan offline, one step per line as
// "<verb> <object>" (the chapter's verbs: fzm::planner::Verb), or with
// --prose as the chapter's sentence (plan_prose). The work is a plain function over streams; the CLI11
// wiring is add_planner_commands (fzm/planner/cli.hpp).

#include <iosfwd>
#include <string>
#include <vector>

namespace fzm::planner {

struct PlanCommandOptions {
  std::string map_file;
  std::string from;
  std::string to;
  std::vector<std::string> blocked;  ///< gateway ids to treat as closed
  bool details = false;              ///< also print each step's sector, target and cost
  bool prose = false;                ///< print the plan as one sentence in the chapter's words instead
};

/// Exit codes: 0 a plan was printed; 1 the map is bad (or unreadable);
/// 2 the request cannot be planned (unknown place or gateway, no route).
int run_plan_command(const PlanCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace fzm::planner
