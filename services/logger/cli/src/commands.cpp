#include <fstream>
#include <iostream>
#include <memory>

#include <spdlog/spdlog.h>

#include "fzm/app/progress.hpp"
#include "fzm/app/service.hpp"
#include "fzm/logger/cli.hpp"
#include "fzm/logger/foxglove/bridge.hpp"
#include "fzm/logger/live.hpp"
#include "fzm/logger/plot.hpp"
#include "fzm/logger/progress.hpp"
#include "fzm/logger/readback.hpp"
#include "fzm/logger/replay.hpp"
#include "fzm/logger/service.hpp"

namespace fzm::logger {

namespace {

// Runs `work` with a participant made from the common options (after the
// signal mask is in place), turning errors into exit codes: 2 for bad
// input, 1 for failures.
template <class F>
int with_participant(const app::CommonOptions& common, const std::string& name, F&& work) {
  app::ShutdownSignal shutdown;
  try {
    app::apply_logging(common, name);
    dds::Participant participant(app::participant_options(common, name));
    return work(participant, shutdown);
  } catch (const app::ConfigError& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 1;
  }
}

template <class F>
int guarded(F&& work) {
  try {
    return work();
  } catch (const std::invalid_argument& e) {
    std::cerr << "fzm: " << e.what() << "\n";
    return 2;
  } catch (const StoreError& e) {
    std::cerr << "fzm: " << e.what() << "\n";
    return 2;
  } catch (const PlotError& e) {
    std::cerr << "fzm plot: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "fzm: " << e.what() << "\n";
    return 1;
  }
}

// Opens `path` for writing, or stdout for "-"/empty.
std::ostream& output(const std::string& path, std::unique_ptr<std::ofstream>& file) {
  if (path.empty() || path == "-") return std::cout;
  file = std::make_unique<std::ofstream>(path, std::ios::binary | std::ios::trunc);
  if (!*file) throw std::invalid_argument(path + ": cannot create");
  return *file;
}

void report(const ExportCounts& c, const std::string& what) {
  if (c.undecodable > 0)
    std::cerr << "fzm: " << c.undecodable << " undecodable samples left out of " << what << "\n";
}

}  // namespace

void add_logger_commands(CLI::App& root, app::CliContext& context) {
  // ---- fzm record
  {
    auto* cmd =
        root.add_subcommand("record", "Record every fzm topic (or a selection) into an SQLite database");
    auto common = std::make_shared<app::CommonOptions>();
    auto settings = std::make_shared<RecordSettings>();
    app::add_common_options(*cmd, *common);
    add_record_options(*cmd, *settings);
    cmd->callback([&context, common, settings] {
      context.exit_code =
          with_participant(*common, "fzm-record", [&](dds::Participant& p, app::ShutdownSignal& s) {
            return record_until(p, s, *settings, std::cout);
          });
    });
  }
  // ---- fzm log info|echo|export
  {
    auto* log = root.add_subcommand("log", "Read a recording: info, echo, export");
    log->require_subcommand(1);
    auto file = std::make_shared<std::string>();
    auto topic = std::make_shared<std::string>();
    auto limit = std::make_shared<std::uint64_t>(0);

    auto* info = log->add_subcommand("info", "Topics, types, counts, time span and losses of a recording");
    info->add_option("FILE", *file, "recording (.db)")->required();
    info->callback([&context, file] {
      context.exit_code = guarded([&] {
        LogFile f(*file);
        write_info(f, std::cout);
        return 0;
      });
    });

    auto* progress = log->add_subcommand(
        "progress", "Print a logger's progress file (--progress-file): samples taken from DDS and committed");
    progress->add_option("FILE", *file, "progress file")->required();
    progress->callback([&context, file] {
      context.exit_code = guarded([&] {
        const auto p = read_progress(*file);
        if (!p) throw StoreError(*file + ": not a progress file (or it does not exist)");
        std::cout << "taken      " << p->taken << "\ncommitted  " << p->committed << "\nnot committed "
                  << p->taken - p->committed << "\npid        " << p->pid << "\n";
        return 0;
      });
    });

    auto* echo = log->add_subcommand("echo", "Print a recorded topic's samples, decoded (YAML-like)");
    echo->add_option("FILE", *file, "recording (.db)")->required();
    echo->add_option("TOPIC", *topic, "topic name, e.g. fzm/mobile/state")->required();
    echo->add_option("-n,--count", *limit, "print at most this many samples (0: all)");
    echo->callback([&context, file, topic, limit] {
      context.exit_code = guarded([&] {
        LogFile f(*file);
        report(echo_topic(f, *topic, std::cout, *limit), "echo");
        return 0;
      });
    });

    auto* exp =
        log->add_subcommand("export", "Export a recording: one topic as CSV or JSON, or everything as MCAP");
    auto csv = std::make_shared<std::string>();
    auto json = std::make_shared<std::string>();
    auto mcap = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    auto include = std::make_shared<std::vector<std::string>>();
    auto exclude = std::make_shared<std::vector<std::string>>();
    exp->add_option("FILE", *file, "recording (.db)")->required();
    auto* o_csv = exp->add_option("--csv", *csv, "export TOPIC as CSV");
    auto* o_json = exp->add_option("--json", *json, "export TOPIC as JSON");
    auto* o_mcap =
        exp->add_option("--mcap", *mcap, "write an MCAP file (omgidl schemas, cdr messages) to OUT");
    o_csv->excludes(o_json)->excludes(o_mcap);
    o_json->excludes(o_mcap);
    exp->add_option("-o,--output", *out, "CSV/JSON output file (default: stdout)");
    exp->add_option("--include", *include, "MCAP: only topics matching these patterns");
    exp->add_option("--exclude", *exclude, "MCAP: leave out topics matching these patterns");
    exp->callback([&context, file, csv, json, mcap, out, include, exclude] {
      context.exit_code = guarded([&] {
        if (csv->empty() && json->empty() && mcap->empty()) {
          throw std::invalid_argument("log export: give one of --csv TOPIC, --json TOPIC, --mcap OUT");
        }
        LogFile f(*file);
        std::unique_ptr<std::ofstream> stream;
        // A progress line on a terminal (app/progress.hpp), only when the
        // export goes to a file: on stdout it would mix with the data.
        const bool to_file = !mcap->empty() || !out->empty();
        app::ProgressLine line("fzm log export", to_file);
        const ExportProgress on_progress = [&line](std::uint64_t done, std::uint64_t total) {
          line.update(done, total, "samples");
        };
        if (!mcap->empty()) {
          std::ofstream m(*mcap, std::ios::binary | std::ios::trunc);
          if (!m) throw std::invalid_argument(*mcap + ": cannot create");
          const auto c = export_mcap(f, *include, *exclude, m, on_progress);
          line.clear();
          std::cerr << "fzm: wrote " << c.samples << " messages to " << *mcap << "\n";
          return 0;
        }
        auto& os = output(*out, stream);
        const auto counts =
            !csv->empty() ? export_csv(f, *csv, os, on_progress) : export_json(f, *json, os, on_progress);
        line.clear();
        report(counts, "the export");
        os.flush();
        return os ? 0 : 1;
      });
    });
  }
  // ---- fzm echo TOPIC
  {
    auto* cmd = root.add_subcommand("echo", "Print a live topic's samples, decoded (YAML-like)");
    auto common = std::make_shared<app::CommonOptions>();
    auto options = std::make_shared<EchoOptions>();
    app::add_common_options(*cmd, *common);
    cmd->add_option("TOPIC", options->topic, "topic name, e.g. fzm/mobile/state")->required();
    cmd->add_option("-n,--count", options->count, "stop after this many samples (0: never)");
    cmd->add_option("--timeout", options->timeout_s, "stop after this many seconds (0: never)");
    cmd->callback([&context, common, options] {
      context.exit_code =
          with_participant(*common, "fzm-echo", [&](dds::Participant& p, app::ShutdownSignal& s) {
            const auto n = live_echo(p, s, *options, std::cout);
            return options->count > 0 && n < options->count ? 1 : 0;
          });
    });
  }
  // ---- fzm topics
  {
    auto* cmd = root.add_subcommand("topics", "List the topics on the domain: type, writers, readers, rate");
    auto common = std::make_shared<app::CommonOptions>();
    auto window = std::make_shared<double>(2.0);
    app::add_common_options(*cmd, *common);
    cmd->add_option("--window", *window, "seconds to listen (discovery and rate)")->capture_default_str();
    cmd->callback([&context, common, window] {
      context.exit_code =
          with_participant(*common, "fzm-topics", [&](dds::Participant& p, app::ShutdownSignal& s) {
            const auto ms = std::chrono::milliseconds(static_cast<std::int64_t>(*window * 1000));
            write_topics(discover_topics(p, s, ms), std::cout);
            return 0;
          });
    });
  }
  // ---- fzm plot FILE -o OUT
  {
    auto* cmd = root.add_subcommand("plot", "Draw a recorded run: world, paths by speed, arm poses, plan");
    auto options = std::make_shared<PlotOptions>();
    auto file = std::make_shared<std::string>();
    auto output = std::make_shared<std::string>();
    auto scenario = std::make_shared<std::string>();
    auto region = std::make_shared<std::string>();
    cmd->add_option("FILE", *file, "recording (.db)")->required();
    cmd->add_option("-o,--output", *output, "figure to write: .png, .svg or .pdf (arm figures: .png)")
        ->required();
    cmd->add_option("--robot", options->robot, "draw only this robot or arm");
    cmd->add_option("--from", options->from_s, "start of the window, simulated seconds");
    cmd->add_option("--to", options->to_s, "end of the window, simulated seconds");
    cmd->add_option("--width", options->width_px, "width in pixels")->capture_default_str();
    cmd->add_option("--height", options->height_px, "height in pixels (0: 4/5 of the width)")
        ->capture_default_str();
    cmd->add_option("--title", options->title, "title (default: the recording's label, else its file name)");
    cmd->add_option("--region", *region,
                    "mobile figures: the world rectangle shown, X0,Y0,X1,Y1 in metres (default: everything)");
    cmd->add_option("--caption", options->caption,
                    "the line under the title (default: the steps, time span, paths and contacts drawn)");
    // Deprecated: robot radii and arm geometry are on the contract now
    // (fzm/sim/robot_description, recorded with the run); reading a scenario
    // here would tie the logger to the simulator's loader.
    cmd->add_option("--scenario", *scenario,
                    "deprecated and ignored: radii and arm geometry come from the "
                    "recording's fzm/sim/robot_description");
    cmd->callback([&context, options, file, output, scenario, region] {
      context.exit_code = guarded([&] {
        PlotOptions o = *options;
        o.output = *output;
        if (!scenario->empty()) {
          std::cerr << "fzm plot: --scenario is deprecated and ignored: robot radii and arm geometry "
                       "come from the recording's "
                    << PlotTopics::kDescription << " (give --title for the scenario's name)\n";
        }
        if (!region->empty()) o.region = figures::parse_region(*region, "--region");
        LogFile f(*file);
        for (const auto& written : plot(f, o, std::cerr)) std::cout << "figure: " << written.string() << "\n";
        return 0;
      });
    });
  }
  // ---- fzm replay FILE [--lockstep]
  {
    auto* cmd = root.add_subcommand(
        "replay",
        "Republish a recording with its timing and stored QoS; or, with --lockstep, play fzm-sim's side of a "
        "recorded lockstep run step by step into fresh controllers and compare their answers with the "
        "recorded ones (exit 1 on any mismatch)");
    auto common = std::make_shared<app::CommonOptions>();
    auto options = std::make_shared<ReplayOptions>();
    auto lockstep = std::make_shared<LockstepReplayOptions>();
    auto lockstep_on = std::make_shared<bool>(false);
    auto file = std::make_shared<std::string>();
    app::add_common_options(*cmd, *common);
    cmd->add_option("FILE", *file, "recording (.db)")->required();
    auto* rate =
        cmd->add_option("--rate", options->rate, "speed factor (2: twice as fast; 0: as fast as possible)")
            ->check(CLI::NonNegativeNumber)
            ->capture_default_str();
    auto* include =
        cmd->add_option("--include", options->include, "replay only topics matching these patterns");
    auto* exclude =
        cmd->add_option("--exclude", options->exclude, "leave out topics matching these patterns");
    auto* delay = cmd->add_option("--start-delay", options->start_delay_s,
                                  "seconds for discovery before the first sample")
                      ->check(CLI::NonNegativeNumber)
                      ->capture_default_str();
    auto* readers = cmd->add_option("--wait-for-readers", options->wait_for_readers,
                                    "first wait until every replayed topic has this many matched readers")
                        ->capture_default_str();
    cmd->add_option("--match-timeout", options->match_timeout_s,
                    "seconds to wait for those readers (--lockstep: for the participants' writers)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    auto* on =
        cmd->add_flag("--lockstep", *lockstep_on,
                      "lockstep replay (docs/logger.md): for each step k, write what fzm-sim wrote (Clock{k} "
                      "with its manifest, states, scans, goals, world), wait like fzm-sim's barrier for the "
                      "participants' acks and commands of step k, compare every answer with the recorded "
                      "one; the participants' own samples are not replayed");
    on->excludes(rate)->excludes(include)->excludes(exclude)->excludes(delay)->excludes(readers);
    cmd->add_option("--step-timeout", lockstep->step_timeout_s,
                    "--lockstep: seconds to wait for one step's answers, then stop (exit 1)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    cmd->add_option("--resend-interval", lockstep->resend_interval_s,
                    "--lockstep: re-send the step's states this often while waiting (as fzm-sim)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    cmd->add_option("--max-steps", lockstep->max_steps, "--lockstep: replay at most this many steps (0: all)")
        ->capture_default_str();
    cmd->add_flag("--stop-on-mismatch", lockstep->stop_on_mismatch,
                  "--lockstep: stop after the step of the first mismatch");
    cmd->callback([&context, common, options, lockstep, lockstep_on, file] {
      if (*lockstep_on) {
        lockstep->match_timeout_s = options->match_timeout_s;
        context.exit_code =
            with_participant(*common, "fzm-replay", [&](dds::Participant& p, app::ShutdownSignal& s) {
              LogFile f(*file);
              const LockstepRecording recording(f);
              ReplayCheck check(recording);
              const auto result = replay_lockstep(p, s, recording, check, *lockstep);
              write_lockstep_report(std::cout, recording, check, result);
              const bool all = lockstep->max_steps > 0 || result.steps == result.recorded_steps;
              return check.mismatch_count() == 0 && !result.timed_out && !result.interrupted && all ? 0 : 1;
            });
        return;
      }
      context.exit_code =
          with_participant(*common, "fzm-replay", [&](dds::Participant& p, app::ShutdownSignal& s) {
            LogFile f(*file);
            const auto stats = replay(p, s, f, *options);
            std::cout << "replayed " << stats.published << " samples";
            if (stats.refused > 0) std::cout << ", " << stats.refused << " refused";
            std::cout << "\n";
            return stats.refused > 0 ? 1 : 0;
          });
    });
  }

  // ---- fzm foxglove [OPTIONS]: fzm-foxglove in this process, its own
  // options (and --help) parsed by the service skeleton as the program's are.
  {
    auto* cmd = root.add_subcommand(
        "foxglove",
        "Serve every topic and the world's 3D scene to Foxglove (fzm-foxglove; docs/foxglove.md)");
    cmd->prefix_command();
    cmd->set_help_flag();  // `fzm foxglove --help` is the service's own help
    cmd->callback([cmd, &context] {
      std::vector<std::string> args{"fzm foxglove"};
      for (const auto& a : cmd->remaining()) args.push_back(a);
      std::vector<const char*> argv;
      for (const auto& a : args) argv.push_back(a.c_str());
      foxglove::BridgeService service;
      context.exit_code = app::run_service(
          static_cast<int>(argv.size()), argv.data(),
          {"fzm foxglove", "Serves every fzm topic and the world's scene to Foxglove over WebSocket"},
          service);
    });
  }
}

}  // namespace fzm::logger
