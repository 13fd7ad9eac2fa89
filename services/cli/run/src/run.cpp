#include "fzm/cli/run.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "fzm/app/progress.hpp"
#include "fzm/cli/expected.hpp"
#include "fzm/cli/repeat.hpp"
#include "fzm/cli/run_figure.hpp"
#include "fzm/cli/scenario_deployment.hpp"
#include "fzm/dds/domain_lease.hpp"
#include "fzm/dds/participant.hpp"
#include "fzm/dds/topics.hpp"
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

// Where a run's logs go unless --logs says: one folder per fzm run process and scenario.
fs::path default_log_dir(const sim::Scenario& scenario) {
  return fs::temp_directory_path() / ("fzm-run-" + std::to_string(::getpid()) + "-" + scenario.name);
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

// On a terminal (and not under --json or --verbose): the run's step of its
// step limit as one line rewritten in place, from fzm/sim/clock read on the
// run's domain (app/progress.hpp). Nothing at all elsewhere: no participant
// is made, so a run in a log or a test is exactly as it was.
class RunProgress {
 public:
  RunProgress(const RunOptions& options, const sim::Scenario& scenario, int domain)
      : line_("fzm run " + scenario.name, !options.json && !options.verbose),
        limit_(options.step_limit.value_or(scenario.end.step_limit)) {
    if (!line_.active()) return;
    try {
      participant_ = std::make_unique<dds::Participant>(
          dds::ParticipantOptions{.domain_id = domain, .name = "fzm-run-progress"});
      clock_ = std::make_unique<dds::Reader<msg::Clock>>(
          *participant_, dds::topics::kClock, [this](const msg::Clock& c, const dds::SampleMeta&) {
            char detail[64];
            std::snprintf(detail, sizeof detail, "steps, sim %.1f s",
                          static_cast<double>(c.sim_time_ns()) * 1e-9);
            line_.update(c.step() + 1, limit_, detail);
          });
    } catch (const std::exception&) {
      clock_.reset();  // no progress line is no reason to fail the run
      participant_.reset();
    }
  }
  ~RunProgress() {
    clock_.reset();  // no callback after this
    line_.clear();
  }
  RunProgress(const RunProgress&) = delete;
  RunProgress& operator=(const RunProgress&) = delete;

 private:
  app::ProgressLine line_;
  std::uint64_t limit_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Reader<msg::Clock>> clock_;
};

// After the run: how its processes ended, then fzm-sim's summary and the
// figure. Returns fzm run's exit status. A repetition (`captured` set)
// takes the summary instead of printing it.
int finish(const RunOptions& options, const RunSite& site, const launcher::RunReport& report,
           const FigureOptions& figure, std::ostream& out, std::ostream& err,
           std::optional<sim::Summary>* captured) {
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
    if (captured) {
      *captured = summary;
    } else if (options.json) {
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
  if (!options.figure.empty()) {
    try {
      const fs::path fzm = fs::path(site.self_dir) / "fzm";
      const auto files =
          draw_recording(::access(fzm.c_str(), X_OK) == 0 ? fzm.string() : "fzm", site.recording, figure,
                         site.scenario_name, figure_caption(summary), site.logs / "plot.log");
      if (options.record.empty()) fs::remove(site.recording);
      for (const auto& f : files) {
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

namespace {

// One run of a loaded scenario: everything after loading it. `log_dir`
// replaces options.log_dir; `captured`: see finish().
int run_loaded(const RunOptions& options, const sim::Scenario& scenario, launcher::SignalFd& signals,
               const std::string& log_dir, std::ostream& out, std::ostream& err,
               std::optional<sim::Summary>* captured) {
  RunSite site;
  site.scenario = fs::absolute(options.scenario);
  site.scenario_name = scenario.name;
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
      if (!options.figure_region.empty())
        parse_figure_region(options.figure_region);  // checked here, drawn by fzm plot
      figure.region = options.figure_region;
    } catch (const std::invalid_argument& e) {
      err << "fzm run: " << e.what() << "\n";
      return 2;
    }
  }
  site.logs = log_dir.empty() ? default_log_dir(scenario) : fs::path(log_dir);
  fs::create_directories(site.logs);
  site.summary = site.logs / "summary.json";
  fs::remove(site.summary);

  // --figure records the run (to a temporary database unless --record names
  // one) and draws it as `fzm plot` does (run_figure.hpp).
  site.recording = !options.record.empty()   ? fs::absolute(options.record)
                   : !options.figure.empty() ? site.logs / "figure.db"
                                             : fs::path();
  if (options.record.empty() && !site.recording.empty()) fs::remove(site.recording);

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
    const RunProgress progress(options, scenario, site.domain);
    launcher::run_deployment(scenario_deployment(scenario, options, site), signals, runtime);
  } catch (const std::exception& e) {
    err << "fzm run: " << e.what() << "\n";
    return 1;
  }
  return finish(options, site, report, figure, out, err, captured);
}

// --repeat N / --check-expected / --write-expected (repeat.hpp,
// expected.hpp): N runs of the scenario, each as a single run would be (its
// own processes, its own freshly leased domain unless --domain names one,
// logs in <logs>/run-<i>), a line each, the distinct hashes, the verdict.
int run_repeated(const RunOptions& options, const sim::Scenario& scenario, launcher::SignalFd& signals,
                 std::ostream& out, std::ostream& err) {
  const int requested = std::max(options.repeat, 1);
  if (!options.record.empty() || !options.figure.empty()) {
    err << "fzm run: --record and --figure make one file of one run; they do not go with --repeat, "
           "--check-expected or --write-expected\n";
    return 2;
  }
  if (options.check_expected && options.write_expected) {
    err << "fzm run: --check-expected and --write-expected exclude each other\n";
    return 2;
  }
  const fs::path file = expected_file_for(fs::path(options.scenario));
  const std::string display = scenario_display_path(fs::path(options.scenario));
  const std::string refresh = refresh_command(display, requested);
  std::optional<Expected> expected;
  if (options.check_expected) {
    // Before any run: a missing file would make every run wasted.
    try {
      expected = read_expected_file(file);
    } catch (const ExpectedError& e) {
      err << "fzm run: " << unreadable_message(e.what(), refresh);
      return kExitExpectedUnreadable;
    }
  }
  const fs::path logs = options.log_dir.empty() ? default_log_dir(scenario) : fs::path(options.log_dir);
  std::vector<RunLine> runs;
  for (int i = 1; i <= requested; ++i) {
    RunLine line;
    line.index = i;
    line.logs = (logs / ("run-" + std::to_string(i))).string();
    std::optional<sim::Summary> summary;
    const auto t0 = std::chrono::steady_clock::now();
    line.status = run_loaded(options, scenario, signals, line.logs, out, err, &summary);
    line.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (summary) {
      line.summary = true;
      line.end_reason = to_string(summary->end);
      line.steps = summary->steps;
      line.state_hash = summary->state_hash;
      line.sim_wall_time_s = summary->wall_time_s;
    }
    runs.push_back(line);
    if (!options.json) out << format_run_line(line, requested) << std::endl;  // one at a time, as they end
    if (!summary || summary->end == sim::EndReason::kInterrupted) break;
  }
  // --write-expected needs the runs to agree; what they agree on is recorded,
  // whatever their end (a scenario may be meant to reach its step limit).
  const Verdict v = verdict(runs, requested, options.write_expected ? std::nullopt : expected);
  const bool agreed = runs_agree(runs, requested);
  int status = v.status;
  if (options.write_expected) {
    if (!agreed) {
      err << "fzm run: not writing " << file.string() << ": " << v.message << "\n";
      status = v.status == 0 ? 1 : v.status;
    } else {
      Expected e;
      e.scenario = scenario.name;
      e.end_reason = runs.front().end_reason;
      e.steps = runs.front().steps;
      e.state_hash = runs.front().state_hash;
      e.runs = requested;
      e.refresh = refresh;
      try {
        write_expected_file(file, e);
        status = 0;
      } catch (const std::exception& x) {
        err << "fzm run: " << x.what() << "\n";
        status = 1;
      }
    }
  }
  if (options.json) {
    out << repeat_json(
               scenario.name, requested, runs, Verdict{status, v.message},
               options.check_expected || options.write_expected ? std::optional(file.string()) : std::nullopt)
        << "\n";
  } else {
    out << format_tally(tally(runs), static_cast<int>(runs.size()));
    if (options.write_expected && status == 0) out << "expected     wrote " << file.string() << "\n";
    if (expected && v.status == 0) out << "expected     " << file.string() << ": every run matches\n";
    if (expected && v.status == kExitHashesDiffer) {
      // Which of the disagreeing runs the file agrees with, if any.
      const auto matching = std::count_if(runs.begin(), runs.end(), [&](const RunLine& r) {
        return compare(*expected, r.end_reason, r.steps, r.state_hash).empty();
      });
      out << "expected     " << file.string() << ": " << matching << " of " << runs.size()
          << " runs match it (" << expected->state_hash << ", " << expected->steps << " steps)\n";
    }
    out << "logs         " << logs.string() << "/run-<i>\n";
  }
  out.flush();  // the tally before the reasons, in a terminal and in a log alike
  if (expected && v.status == kExitExpectedMismatch) {
    for (const auto& r : runs) {
      const auto d = compare(*expected, r.end_reason, r.steps, r.state_hash);
      if (d.empty()) continue;
      err << "fzm run: " << mismatch_message(file.string(), r.index, requested, d, refresh);
      break;  // the runs agree (one hash), so the first says it for all
    }
  } else if (status != 0 && !v.message.empty() && !options.write_expected) {
    err << "fzm run: " << v.message << "\n";
  }
  return status;
}

}  // namespace

int run_scenario(const RunOptions& options, std::ostream& out, std::ostream& err) {
  // Before any thread exists (the figure's participant): the launcher reads
  // SIGCHLD and stop signals from a signalfd, which needs them blocked in
  // every thread. Ctrl-C then stops the run the way `fzm launch` stops.
  // A repetition keeps the one signalfd for all its runs, so a Ctrl-C
  // between two runs is not lost (it stops the next one at once).
  launcher::SignalFd signals(launcher::launcher_signals());
  sim::Scenario scenario;
  try {
    scenario = sim::load_scenario_file(options.scenario);
  } catch (const sim::LoadError& e) {
    err << "fzm run: " << e.what() << "\n";
    return 2;
  }
  if (options.repeat > 0 || options.check_expected || options.write_expected)
    return run_repeated(options, scenario, signals, out, err);
  return run_loaded(options, scenario, signals, options.log_dir, out, err, nullptr);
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
  cmd->add_option("--participant", options->participants,
                  "with --controller: a lockstep participant among those commands (repeatable; the "
                  "scenario's participants name the processes they replace)");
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
  cmd->add_option("--await", options->await,
                  "before step 0, fzm-sim also waits until the process of this name started outside the run "
                  "reports ready on fzm/logger/status (fzm-foxglove --ready-when-clients, docs/foxglove.md; "
                  "another fzm-logger); repeatable")
      ->allow_extra_args(false);  // one name each: SCENARIO may follow
  cmd->add_option("--repeat", options->repeat,
                  "run the scenario N times in a row; print a line per run and the distinct state hashes "
                  "(exit 9 when they differ; docs/cli.md)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--check-expected", options->check_expected,
                "compare every run with the scenario's <stem>.expected.json (exit 10 on a difference, 11 "
                "when the file is missing or malformed)");
  cmd->add_flag("--write-expected", options->write_expected,
                "write the scenario's <stem>.expected.json from the runs (with --repeat N: only when all N "
                "hashes are equal)");
  cmd->callback([options, &context] { context.exit_code = run_scenario(*options, std::cout, std::cerr); });
}

}  // namespace fzm::cli
