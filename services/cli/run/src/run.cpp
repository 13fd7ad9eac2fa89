#include "fzm/cli/run.hpp"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "fzm/cli/run_figure.hpp"
#include "fzm/cli/scenario_deployment.hpp"
#include "fzm/dds/domain_lease.hpp"
#include "fzm/launcher/runtime.hpp"
#include "fzm/process/binaries.hpp"
#include "fzm/sim/loader.hpp"
#include "fzm/sim/summary.hpp"

namespace fzm::cli {

namespace fs = std::filesystem;

namespace {

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Reports the processes that ended badly on their own (a stop from the run
// itself, SIGTERM, is not worth a line). Returns the failed start, if any.
std::optional<std::string> report_processes(const launcher::RunReport& report, const fs::path& logs,
                                            std::ostream& err) {
  std::optional<std::string> not_started;
  for (const auto& p : report.processes) {
    if (p.pid == 0 && !p.last_failure.empty() && !not_started) not_started = p.last_failure;
    if (p.name == "sim" || !p.last_exit) continue;
    const auto& s = *p.last_exit;
    if (!s.success() && !(s.signaled && s.code == SIGTERM) && !(s.code == 128 + SIGTERM)) {
      err << "fzm run: " << p.name << " " << s.describe() << " (log: " << (logs / (p.name + ".log")).string()
          << ")\n";
    }
  }
  return not_started;
}

// After the run: how its processes ended, then fzm-sim's summary and the
// figure. Returns fzm run's exit status.
int finish(const RunOptions& options, const RunSite& site, const launcher::RunReport& report,
           FigureRecorder* recorder, const FigureOptions& figure, std::ostream& out, std::ostream& err) {
  if (report.deadline_passed) {
    err << "fzm run: the run did not end within " << options.timeout_s << " s; stopping it\n";
    return 1;
  }
  if (const auto failed = report_processes(report, site.logs, err)) {
    const std::string prefix = "could not start: ";
    err << "fzm run: cannot start a process: "
        << (failed->rfind(prefix, 0) == 0 ? failed->substr(prefix.size()) : *failed) << "\n";
    return 1;
  }
  const auto& sim = report.processes.back();
  const process::ExitStatus status = sim.last_exit.value_or(process::ExitStatus{});
  if (!fs::exists(site.summary)) {
    err << "fzm run: fzm-sim " << status.describe()
        << " without a summary (log: " << (site.logs / "sim.log").string() << ")\n";
    return status.shell_code() == 0 ? 1 : status.shell_code();
  }
  sim::Summary summary;
  try {
    summary = sim::summary_from_json(read_file(site.summary));
    if (options.json) {
      out << to_json(summary) << "\n";
    } else {
      out << to_text(summary);
      out << "logs         " << site.logs.string() << "\n";
      if (!options.record.empty()) out << "recording    " << options.record << "\n";
    }
  } catch (const std::exception& e) {
    err << "fzm run: " << e.what() << "\n";
    return 1;
  }
  if (recorder) {
    try {
      recorder->settle(std::chrono::milliseconds(3000));
      for (const auto& f : recorder->write(figure, &summary)) {
        if (!options.json) out << "figure       " << f.string() << "\n";
      }
    } catch (const std::exception& e) {
      err << "fzm run: " << e.what() << "\n";
      return 1;
    }
  }
  return status.shell_code();
}

}  // namespace

std::string binary_override_variable(const std::string& name) {
  return process::override_variable("fzm-" + name);
}

std::vector<std::string> resolve_process(const std::string& name, const std::string& dir) {
  return process::command_for("fzm-" + name, {dir});
}

int run_scenario(const RunOptions& options, std::ostream& out, std::ostream& err) {
  // Before any thread exists (the figure's participant): the launcher reads
  // SIGCHLD and stop signals from a signalfd, which needs them blocked in
  // every thread. Ctrl-C then stops the run the way `fzm launch` stops.
  launcher::SignalFd signals(launcher::launcher_signals());
  sim::Scenario scenario;
  try {
    scenario = sim::load_scenario_file(options.scenario);
  } catch (const sim::LoadError& e) {
    err << "fzm run: " << e.what() << "\n";
    return 2;
  }
  RunSite site;
  site.scenario = fs::absolute(options.scenario);
  site.self_dir = process::self_dir();
  // The same lease as the tests' harness, so runs and tests never share a domain.
  std::unique_ptr<dds::DomainLease> lease;
  try {
    if (options.domain) {
      site.domain = *options.domain;
    } else {
      lease = std::make_unique<dds::DomainLease>();
      site.domain = lease->id();
    }
  } catch (const std::exception& e) {
    err << "fzm run: " << e.what() << "\n";
    return 1;
  }
  FigureOptions figure;
  if (!options.figure.empty()) {
    try {
      figure.file = fs::absolute(options.figure);
      if (!options.figure_size.empty())
        std::tie(figure.width_px, figure.height_px) = parse_figure_size(options.figure_size);
      if (!options.figure_region.empty()) figure.region = parse_figure_region(options.figure_region);
    } catch (const std::invalid_argument& e) {
      err << "fzm run: " << e.what() << "\n";
      return 2;
    }
  }
  site.logs = options.log_dir.empty() ? fs::temp_directory_path() /
                                            ("fzm-run-" + std::to_string(::getpid()) + "-" + scenario.name)
                                      : fs::path(options.log_dir);
  fs::create_directories(site.logs);
  site.summary = site.logs / "summary.json";
  fs::remove(site.summary);

  // The figure's readers join before fzm-sim starts and are counted in its
  // --min-subscribers, so the first step's samples are seen.
  std::unique_ptr<FigureRecorder> recorder;
  if (!options.figure.empty()) {
    try {
      recorder = std::make_unique<FigureRecorder>(scenario, site.domain);
    } catch (const std::exception& e) {
      err << "fzm run: cannot start a process: " << e.what() << "\n";
      return 1;
    }
    site.extra_readers = 1;
  }

  launcher::RunReport report;
  launcher::RuntimeOptions runtime;
  runtime.out = &out;
  runtime.err = &err;
  runtime.log = false;
  runtime.report = &report;
  if (options.timeout_s > 0.0) {
    runtime.deadline = launcher::Clock::now() + std::chrono::duration_cast<launcher::Clock::duration>(
                                                    std::chrono::duration<double>(options.timeout_s));
  }
  try {
    launcher::run_deployment(scenario_deployment(scenario, options, site), signals, runtime);
  } catch (const std::exception& e) {
    err << "fzm run: " << e.what() << "\n";
    return 1;
  }
  return finish(options, site, report, recorder.get(), figure, out, err);
}

void add_run_commands(CLI::App& root, app::CliContext& context) {
  auto options = std::make_shared<RunOptions>();
  auto* cmd =
      root.add_subcommand("run", "Run a scenario: fzm-sim and its services on a fresh domain, in lockstep");
  cmd->add_option("SCENARIO", options->scenario, "scenario file (docs/sim.md)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", options->json, "print the summary as one JSON object");
  cmd->add_option("--record", options->record, "record every topic with fzm-logger into this database");
  cmd->add_option("--controller", options->controllers,
                  "a command line to start instead of the scenario's processes (repeatable)");
  cmd->add_option("--step-limit", options->step_limit, "override the scenario's step limit")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--realtime", options->realtime, "pace steps by the wall clock instead of lockstep");
  cmd->add_option("--domain", options->domain, "DDS domain id (default: a free one)")
      ->check(CLI::Range(0, 232));
  cmd->add_option("--timeout", options->timeout_s, "give up after this many wall-clock seconds (0: never)");
  cmd->add_option("--logs", options->log_dir, "directory for the processes' output (default: under /tmp)");
  cmd->add_option("--figure", options->figure,
                  "draw the run into this PNG: Fig. 9-like for robots, Fig. 8-like per arm (docs/sim.md)");
  cmd->add_option("--figure-size", options->figure_size,
                  "the figure's size in pixels, WxH (default 1000x800)");
  cmd->add_option("--figure-region", options->figure_region,
                  "mobile figures: the world rectangle shown, X0,Y0,X1,Y1 in metres (default: everything)");
  cmd->add_flag("-v,--verbose", options->verbose, "let the processes write to this terminal");
  cmd->callback([options, &context] { context.exit_code = run_scenario(*options, std::cout, std::cerr); });
}

}  // namespace fzm::cli
