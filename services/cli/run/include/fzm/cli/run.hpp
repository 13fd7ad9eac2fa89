#pragma once
// `fzm run SCENARIO`: launches fzm-sim and the processes the scenario names
// on a fresh DDS domain, waits for the run to end by itself and prints its
// summary. The scenario becomes a launcher Deployment
// (scenario_deployment.hpp) that fzm::launcher::run_deployment runs, as
// `fzm launch` runs a deployment file. run_scenario() is the work;
// add_run_commands() wires it into `fzm`.

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "fzm/app/cli_context.hpp"

namespace fzm::cli {

struct RunOptions {
  std::string scenario;
  bool json = false;
  std::string record;                    // fzm-logger database to write, if any
  std::vector<std::string> controllers;  // command lines replacing the scenario's processes
  // With `controllers`: the lockstep participants among them (the
  // scenario's list names the processes they replace, so it does not apply).
  std::vector<std::string> participants;
  std::optional<std::uint64_t> step_limit;
  bool realtime = false;
  std::optional<int> domain;  // default: a free one
  double timeout_s = 0.0;     // wall-clock limit for the whole run; 0: none
  std::string log_dir;        // processes' output; default: a fresh directory under /tmp
  bool verbose = false;       // processes write to this terminal instead
  std::string figure;         // PNG to draw the run into, if any (run_figure.hpp)
  std::string figure_size;    // "WxH"; empty: 1000x800
  std::string figure_region;  // "X0,Y0,X1,Y1" (mobile figures); empty: everything
  // --repeat N: N runs in a row, one line each and the distinct hashes
  // (repeat.hpp); 0: one run, its summary printed as always.
  int repeat = 0;
  bool check_expected = false;  // compare every run with <stem>.expected.json (expected.hpp)
  bool write_expected = false;  // write <stem>.expected.json from the runs (all hashes equal)
  // --await NAME: fzm-sim also waits before step 0 for the fzm/logger/status
  // of these processes started outside the run (an fzm-foxglove with
  // --ready-when-clients, docs/foxglove.md; another fzm-logger).
  std::vector<std::string> await;
};

// The command that runs a scenario's logical process `name` ("navigator",
// "arm", "planner", "test-controller", "logger"): program fzm-<name> by the
// project's one rule (fzm::process::command_for): $FZM_<NAME>_BIN split on
// spaces if set (FZM_NAVIGATOR_BIN, FZM_TEST_CONTROLLER_BIN, ...), else
// fzm-<name> in `self_dir` (beside the running executable), else on the PATH.
std::vector<std::string> resolve_process(const std::string& name, const std::string& self_dir);
std::string binary_override_variable(const std::string& name);

// Returns the exit status: fzm-sim's (docs/sim.md), 2 for a bad scenario
// or usage, 1 when something could not be started or the timeout passed.
// With `repeat`, `check_expected` or `write_expected`: the repetition's
// status instead (repeat.hpp, verdict(); docs/cli.md).
int run_scenario(const RunOptions& options, std::ostream& out, std::ostream& err);

void add_run_commands(CLI::App& root, app::CliContext& context);

}  // namespace fzm::cli
