#pragma once
// fzm-logger as a process (and `fzm record`): options, the recording loop,
// and the summary printed when it stops.

#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "fzm/app/service.hpp"
#include "fzm/logger/recorder.hpp"

namespace fzm::logger {

struct RecordSettings {
  std::string output;  // empty: fzm-<UTC date>-<time>.db in the working directory
  std::string label;
  std::vector<std::string> include;
  std::vector<std::string> exclude;
  std::vector<std::string> await_writers;  // "TOPIC=N": ready once each reader matched N writers
  int await_heartbeats = 0;                // ready once heartbeats from this many processes arrived
  double split_mb = 0.0;
  double split_s = 0.0;
  double duration_s = 0.0;  // 0: until SIGINT/SIGTERM
  int batch_samples = 10000;
  int batch_ms = 20;
  int ack_delay_ms = 20;           // RecorderOptions::ack_delay
  std::string if_exists = "fail";  // or "next": keep an existing file, record into run.1.db…
  std::string progress_file;       // empty: none (docs/logger.md "What a crash can lose")
};

void add_record_options(CLI::App& app, RecordSettings& settings);
// Validates; throws app::ConfigError naming the option.
RecorderOptions recorder_options(const RecordSettings& settings);

// Records until shutdown is requested or the duration passes; writes the
// summary to `summary`. Exit code: 0, or 1 when the store failed.
int record_until(dds::Participant& participant, app::ShutdownSignal& shutdown, const RecordSettings& settings,
                 std::ostream& summary);

class LoggerService : public app::Service {
 public:
  void add_options(CLI::App& app) override { add_record_options(app, settings_); }
  void configure(app::ServiceContext& context) override;
  int run(app::ServiceContext& context) override;

 private:
  RecordSettings settings_;
};

}  // namespace fzm::logger
