#pragma once
/// @file
/// fzm-planner's parameter file (config/planner.yaml, `fzm-planner --params`):
/// the geometric level's execution parameters and the topological level's
/// replanning limit. Every field declared once (src/params.cpp), listed by
/// param_list() and in docs/planner.md; defaults are the structs'.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "fzm/config/error.hpp"
#include "fzm/config/listing.hpp"
#include "fzm/planner/execution.hpp"

namespace fzm::planner {

/// A parameter file that cannot be used: "file:line: field: problem".
class ParamError : public config::ConfigError {
 public:
  using ConfigError::ConfigError;
};

struct PlannerParams {
  ExecutionParams execution;
  std::uint32_t max_replans = 10;  ///< replans per mission before it fails
  /// The topological level's arrival check: the robot's pose this close to the goal.
  double arrival_tolerance_m = 0.5;
  /// No clock or state from the simulator this long (wall clock): missions
  /// are paused (as fzm-navigator's --peer-timeout reports its robots stopped).
  double sim_silence_s = 1.5;
  /// ... and this long (at least sim_silence_s): with --exit-on-clock-end the
  /// process exits with status 3 (as fzm-navigator's --peer-exit-after).
  double sim_exit_after_s = 5.0;
  std::string source = "<defaults>";
};

/// Reads and validates a parameter file. Throws ParamError.
PlannerParams load_params(const std::filesystem::path& path);
/// `text` parsed as if it were the file `name`.
PlannerParams parse_params(std::string_view text, const std::string& name);
/// Every field: key, unit, range, default, meaning.
std::vector<config::ParamInfo> param_list();

}  // namespace fzm::planner
