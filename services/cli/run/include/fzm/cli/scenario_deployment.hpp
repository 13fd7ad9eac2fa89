#pragma once
// What `fzm run` hands to the launcher: a scenario turned into the same
// fzm::launcher::Deployment a deployment file parses into. In start order:
// fzm-logger (with --record), the scenario's processes (or the --controller
// command lines instead), then fzm-sim, the one required process, whose end
// ends the run. Every process gets the run's domain, the scenario's
// directory as working directory and its own log file (or, verbose, the
// terminal). The readiness arguments come from the topic catalogue
// (run_record.hpp): the logger awaits each writer and heartbeat of the run,
// fzm-sim awaits the logger and its subscribers.

#include <filesystem>
#include <string>

#include "fzm/cli/run.hpp"
#include "fzm/launcher/deployment.hpp"
#include "fzm/sim/scenario.hpp"

namespace fzm::cli {

// Where and how the run happens, decided by run_scenario() before the
// deployment is built.
struct RunSite {
  std::filesystem::path scenario;  // absolute
  std::filesystem::path logs;      // <logs>/<name>.log per process
  std::filesystem::path summary;   // fzm-sim --summary
  int domain = 0;
  std::string self_dir;   // where the project's programs are looked up first
  int extra_readers = 0;  // readers of the run's own (the figure's) fzm-sim waits for
};

// The instance name of the logger `fzm run --record` starts.
inline constexpr const char* kRunLogger = "fzm-logger";

// The deployment's processes are named "logger", the scenario's names (or
// "controller1", "controller2", ...) and "sim"; their log files
// <logs>/<name>.log.
launcher::Deployment scenario_deployment(const sim::Scenario& scenario, const RunOptions& options,
                                         const RunSite& site);

}  // namespace fzm::cli
