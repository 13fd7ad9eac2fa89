#include "fzm/cli/scenario_deployment.hpp"

#include "fzm/cli/run_record.hpp"
#include "fzm/process/binaries.hpp"

namespace fzm::cli {

launcher::Deployment scenario_deployment(const sim::Scenario& scenario, const RunOptions& options,
                                         const RunSite& site) {
  launcher::Deployment d;
  d.file = site.scenario.string();
  d.name = scenario.name;
  d.start_failure_stops = true;  // a run without one of its processes would only wait, then fail
  auto add = [&](const std::string& name, std::vector<std::string> argv) -> launcher::ProcessSpec& {
    if (argv.empty()) argv.emplace_back();  // an empty --controller: its start fails, the run with it
    launcher::ProcessSpec p;
    p.name = name;
    p.command = argv.front();
    p.executable = argv.front();
    p.args.assign(argv.begin() + 1, argv.end());
    p.domain = site.domain;
    p.required = false;  // only fzm-sim's end ends the run
    p.service = false;   // no --profile: the run uses the built-in loopback transport
    p.working_dir = site.scenario.parent_path().string();  // relative arguments resolve beside the scenario
    p.output =
        options.verbose ? launcher::ProcessSpec::Output::kInherit : launcher::ProcessSpec::Output::kFile;
    p.log_file = (site.logs / (name + ".log")).string();
    d.processes.push_back(std::move(p));
    return d.processes.back();
  };

  int subscribers = site.extra_readers;
  if (!site.recording.empty()) {
    // The logger awaits a writer on each topic for each process of the run
    // that writes it, and fzm-sim awaits the logger: step 0 comes only when
    // both ends of every match are made (docs/logger.md).
    auto argv = resolve_process("logger", site.self_dir);
    argv.insert(argv.end(), {"-o", site.recording.string(), "--name", kRunLogger, "--label", scenario.name});
    for (const auto& [topic, count] : recorded_writers(scenario, options.controllers))
      argv.insert(argv.end(), {"--await-writers", topic + "=" + std::to_string(count)});
    argv.insert(argv.end(),
                {"--await-heartbeats", std::to_string(heartbeat_processes(scenario, options.controllers))});
    add("logger", argv);
    ++subscribers;
  }
  if (!options.controllers.empty()) {
    for (std::size_t i = 0; i < options.controllers.size(); ++i)
      add("controller" + std::to_string(i + 1), process::split_command_line(options.controllers[i]));
  } else {
    for (const auto& p : scenario.processes) {
      auto argv = resolve_process(p.name, site.self_dir);
      argv.insert(argv.end(), p.args.begin(), p.args.end());
      add(p.name, argv);
    }
  }
  // The logger, the figure and every controller see step 0: each process
  // of a scenario reads its robots' or arms' state (navigator, planner,
  // arm), so counting them all keeps two controllers from making up the
  // number while the logger is still matching (exp1 once began at step 70).
  if (subscribers > 0) {
    subscribers += static_cast<int>(options.controllers.empty() ? scenario.processes.size()
                                                                : options.controllers.size());
  }
  auto argv = resolve_process("sim", site.self_dir);
  argv.insert(argv.end(), {"--scenario", site.scenario.string(), "--summary", site.summary.string()});
  if (options.step_limit) argv.insert(argv.end(), {"--step-limit", std::to_string(*options.step_limit)});
  if (options.realtime) argv.insert(argv.end(), {"--mode", "realtime"});
  if (!options.controllers.empty() && !scenario.wait_participants.empty()) {
    std::string list;
    for (const auto& p : options.participants) list += (list.empty() ? "" : ",") + p;
    argv.insert(argv.end(), {"--participants", list.empty() ? "none" : list});
  }
  if (subscribers > 0) argv.insert(argv.end(), {"--min-subscribers", std::to_string(subscribers)});
  if (!site.recording.empty()) argv.insert(argv.end(), {"--await-logger", kRunLogger});
  for (const auto& name : options.await) argv.insert(argv.end(), {"--await-logger", name});
  auto& sim = add("sim", argv);
  sim.required = true;                               // its end ends the run
  sim.stop_grace = std::chrono::milliseconds(5000);  // time to write its summary when stopped
  return d;
}

}  // namespace fzm::cli
