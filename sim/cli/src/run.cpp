#include "fzm/sim/run.hpp"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "fzm/dds/domain_lease.hpp"
#include "fzm/process/child.hpp"
#include "fzm/sim/loader.hpp"
#include "fzm/sim/run_figure.hpp"
#include "fzm/sim/run_record.hpp"
#include "fzm/sim/summary.hpp"

namespace fzm::sim {

namespace fs = std::filesystem;

namespace {

// The instance name of the logger `fzm run --record` starts.
constexpr const char* kRunLogger = "fzm-logger";

std::vector<std::string> split(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::string self_dir() {
  std::error_code ec;
  const auto exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::string binary_override_variable(const std::string& name) {
  std::string v = "FZM_";
  for (char c : name) v += c == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return v + "_BIN";
}

std::vector<std::string> resolve_process(const std::string& name, const std::string& dir) {
  if (const char* override = std::getenv(binary_override_variable(name).c_str()); override && *override) {
    return split(override);
  }
  const std::string binary = "fzm-" + name;
  if (!dir.empty() && ::access((fs::path(dir) / binary).c_str(), X_OK) == 0)
    return {(fs::path(dir) / binary).string()};
  return {binary};
}

int run_scenario(const RunOptions& options, std::ostream& out, std::ostream& err) {
  using Clock = std::chrono::steady_clock;
  Scenario scenario;
  try {
    scenario = load_scenario_file(options.scenario);
  } catch (const LoadError& e) {
    err << "fzm run: " << e.what() << "\n";
    return 2;
  }
  const fs::path scenario_path = fs::absolute(options.scenario);
  const std::string here = self_dir();
  // The same lease as the tests' harness, so runs and tests never share a domain.
  std::unique_ptr<dds::DomainLease> lease;
  int domain = 0;
  try {
    if (options.domain) {
      domain = *options.domain;
    } else {
      lease = std::make_unique<dds::DomainLease>();
      domain = lease->id();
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
  fs::path logs =
      options.log_dir.empty()
          ? fs::temp_directory_path() / ("fzm-run-" + std::to_string(::getpid()) + "-" + scenario.name)
          : fs::path(options.log_dir);
  fs::create_directories(logs);
  const fs::path summary_file = logs / "summary.json";
  fs::remove(summary_file);
  // --figure records the run (to a temporary database unless --record names
  // one) and draws it as `fzm plot` does (run_figure.hpp).
  const fs::path recording = !options.record.empty()   ? fs::absolute(options.record)
                             : !options.figure.empty() ? logs / "figure.db"
                                                       : fs::path();
  if (options.record.empty() && !recording.empty()) fs::remove(recording);

  // Everything the run starts, in start order; stopped in reverse.
  std::vector<std::pair<std::string, process::Child>> children;
  auto start = [&](const std::string& name, std::vector<std::string> argv) -> process::Child& {
    process::Spec spec;
    spec.argv = std::move(argv);
    spec.env["FZM_DOMAIN"] = std::to_string(domain);
    spec.working_dir = scenario_path.parent_path().string();
    spec.output = options.verbose ? process::Output::kInherit : process::Output::kFile;
    spec.output_file = (logs / (name + ".log")).string();
    children.emplace_back(name, process::Child::spawn(spec));
    return children.back().second;
  };
  auto stop_all = [&] {
    for (auto it = children.rbegin(); it != children.rend(); ++it) {
      if (it->second.running()) it->second.terminate(std::chrono::milliseconds(3000));
    }
  };

  int subscribers = 0;
  try {
    if (!recording.empty()) {
      // The logger awaits a writer on each topic for each process of the run
      // that writes it, and fzm-sim awaits the logger: step 0 comes only when
      // both ends of every match are made (docs/logger.md).
      auto argv = resolve_process("logger", here);
      argv.insert(argv.end(), {"-o", recording.string(), "--name", kRunLogger, "--label", scenario.name});
      for (const auto& [topic, count] : recorded_writers(scenario, options.controllers))
        argv.insert(argv.end(), {"--await-writers", topic + "=" + std::to_string(count)});
      argv.insert(argv.end(),
                  {"--await-heartbeats", std::to_string(heartbeat_processes(scenario, options.controllers))});
      start("logger", argv);
      ++subscribers;
    }
    if (!options.controllers.empty()) {
      for (std::size_t i = 0; i < options.controllers.size(); ++i) {
        start("controller" + std::to_string(i + 1), split(options.controllers[i]));
      }
    } else {
      for (const auto& p : scenario.processes) {
        auto argv = resolve_process(p.name, here);
        argv.insert(argv.end(), p.args.begin(), p.args.end());
        start(p.name, argv);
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
    std::vector<std::string> sim{"--scenario", scenario_path.string(), "--summary", summary_file.string()};
    if (options.step_limit) sim.insert(sim.end(), {"--step-limit", std::to_string(*options.step_limit)});
    if (options.realtime) sim.insert(sim.end(), {"--mode", "realtime"});
    if (subscribers > 0) sim.insert(sim.end(), {"--min-subscribers", std::to_string(subscribers)});
    if (!recording.empty()) sim.insert(sim.end(), {"--await-logger", kRunLogger});
    auto argv = resolve_process("sim", here);
    argv.insert(argv.end(), sim.begin(), sim.end());
    start("sim", argv);
  } catch (const std::exception& e) {
    err << "fzm run: cannot start a process: " << e.what() << "\n";
    stop_all();
    return 1;
  }

  process::Child& sim = children.back().second;
  const auto deadline = options.timeout_s > 0.0
                            ? Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                 std::chrono::duration<double>(options.timeout_s))
                            : Clock::time_point::max();
  std::optional<process::ExitStatus> status;
  while (!(status = sim.wait_for(std::chrono::milliseconds(100)))) {
    if (Clock::now() >= deadline) {
      err << "fzm run: the run did not end within " << options.timeout_s << " s; stopping it\n";
      sim.terminate(std::chrono::milliseconds(5000));
      stop_all();
      return 1;
    }
  }
  stop_all();
  for (const auto& [name, child] : children) {
    if (name == "sim") continue;
    const auto s = child.status();
    if (s && !s->success() && !(s->signaled && s->code == SIGTERM) && !(s->code == 128 + SIGTERM)) {
      err << "fzm run: " << name << " " << s->describe() << " (log: " << (logs / (name + ".log")).string()
          << ")\n";
    }
  }
  if (!fs::exists(summary_file)) {
    err << "fzm run: fzm-sim " << status->describe()
        << " without a summary (log: " << (logs / "sim.log").string() << ")\n";
    return status->shell_code() == 0 ? 1 : status->shell_code();
  }
  Summary summary;
  try {
    summary = summary_from_json(read_file(summary_file));
    if (options.json) {
      out << to_json(summary) << "\n";
    } else {
      out << to_text(summary);
      out << "logs         " << logs.string() << "\n";
      if (!options.record.empty()) out << "recording    " << options.record << "\n";
    }
  } catch (const std::exception& e) {
    err << "fzm run: " << e.what() << "\n";
    return 1;
  }
  if (!options.figure.empty()) {
    try {
      const fs::path fzm = fs::path(here) / "fzm";
      const auto files = draw_recording(::access(fzm.c_str(), X_OK) == 0 ? fzm.string() : "fzm", recording,
                                        figure, scenario.name, figure_caption(summary), logs / "plot.log");
      if (options.record.empty()) fs::remove(recording);
      for (const auto& f : files) {
        if (!options.json) out << "figure       " << f.string() << "\n";
      }
    } catch (const std::exception& e) {
      err << "fzm run: " << e.what() << "\n";
      return 1;
    }
  }
  return status->shell_code();
}

void add_sim_commands(CLI::App& root, app::CliContext& context) {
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

}  // namespace fzm::sim
