#include "fzm/logger/service.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <iostream>

#include <spdlog/spdlog.h>

#include "fzm/logger/select.hpp"

namespace fzm::logger {

void add_record_options(CLI::App& app, RecordSettings& s) {
  app.add_option("-o,--output", s.output, "database file to create (default: fzm-<date>-<time>.db)");
  app.add_option("--label", s.label, "label stored with the recording");
  app.add_option("--include", s.include, "record only topics matching these patterns ('*' wildcard)");
  app.add_option("--exclude", s.exclude, "do not record topics matching these patterns");
  app.add_option("--await-writers", s.await_writers,
                 "TOPIC=N: report ready (fzm/logger/status) only once the reader of TOPIC has matched N "
                 "writers (repeatable; docs/logger.md)");
  app.add_option("--await-heartbeats", s.await_heartbeats,
                 "report ready only once heartbeats from this many processes have arrived, which shows "
                 "their writers have matched this logger's readers on their side too (docs/logger.md)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--split-mb", s.split_mb, "start a new file after this many MB of samples (0: never)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--split-s", s.split_s, "start a new file after this many seconds (0: never)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--duration", s.duration_s, "stop after this many seconds (0: at SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--batch-samples", s.batch_samples, "commit at least every N samples")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  app.add_option("--batch-ms", s.batch_ms, "commit a sample at most this many ms after it arrived")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  app.add_option("--ack-delay-ms", s.ack_delay_ms,
                 "acknowledge writers' heartbeats after gathering them this long (0: at once, the project's "
                 "default for its other readers; docs/logger.md \"Benchmark\")")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  app.add_option("--if-exists", s.if_exists,
                 "when the output exists (a restarted logger's): fail, or next: keep it and record into the "
                 "first free run.1.db, run.2.db, ... (docs/logger.md)")
      ->check(CLI::IsMember({"fail", "next"}))
      ->capture_default_str();
  app.add_option("--progress-file", s.progress_file,
                 "keep the samples taken from DDS and committed in this small memory-mapped file, readable "
                 "while recording and after a crash (fzm log progress FILE; docs/logger.md)");
}

RecorderOptions recorder_options(const RecordSettings& s) {
  RecorderOptions o;
  o.store.path = s.output;
  if (o.store.path.empty()) {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char name[64];
    std::strftime(name, sizeof name, "fzm-%Y%m%d-%H%M%S.db", &tm);
    o.store.path = name;
  }
  o.store.label = s.label;
  o.store.batch_max_samples = static_cast<std::size_t>(s.batch_samples);
  o.store.queue_limit = static_cast<std::size_t>(s.batch_samples);
  o.store.batch_max_age = std::chrono::milliseconds(s.batch_ms);
  o.store.progress_file = s.progress_file;
  o.store.next_if_exists = s.if_exists == "next";
  if (!std::isfinite(s.split_mb) || s.split_mb < 0) throw app::ConfigError("--split-mb must be >= 0");
  o.store.split_bytes = static_cast<std::uint64_t>(s.split_mb * 1e6);
  o.store.split_after = std::chrono::seconds(static_cast<std::int64_t>(std::llround(s.split_s)));
  if (s.split_s > 0 && o.store.split_after.count() == 0)
    throw app::ConfigError("--split-s must be >= 1 when set");
  o.include = s.include;
  o.exclude = s.exclude;
  o.ack_delay = std::chrono::milliseconds(s.ack_delay_ms);
  return o;
}

int record_until(dds::Participant& participant, app::ShutdownSignal& shutdown, const RecordSettings& settings,
                 std::ostream& summary) {
  const auto options = recorder_options(settings);
  // Before the recorder: this process then owns the generated type for the
  // status topic, and the recorder reads its own status through it.
  dds::Writer<msg::LoggerStatus> status_writer(participant, dds::topics::kLoggerStatus);
  msg::LoggerStatus status;
  status.name(participant.name());
  status.file(options.store.path);
  status.label(options.store.label);
  auto publish_status = [&](const Recorder& r, bool ready) {
    const auto stats = r.stats();
    const auto matched = r.matched_per_topic();
    status.stamp_ns(now_ns());
    status.committed(stats.committed);
    status.batches(stats.batches);
    status.ready(ready);
    if (!stats.files.empty()) status.file(stats.files.back());
    std::uint64_t lost = 0;
    status.topics().resize(r.topics().size());
    for (std::size_t i = 0; i < r.topics().size() && i < stats.topics.size(); ++i) {
      status.topics()[i].topic(r.topics()[i].name);
      status.topics()[i].samples(stats.topics[i].samples);
      status.topics()[i].lost(stats.topics[i].lost);
      status.topics()[i].writers(i < matched.size() ? static_cast<std::uint32_t>(matched[i]) : 0U);
      lost += stats.topics[i].lost;
    }
    status.lost(lost);
    status_writer.write(status);
  };
  // The awaited writers are checked before the file is created.
  std::vector<std::string> recorded;
  for (const auto& t : catalogue_topics()) {
    if (topic_selected(t.info.name, options.include, options.exclude)) recorded.push_back(t.info.name);
  }
  std::vector<AwaitedWriters> awaited;
  try {
    awaited = parse_awaited_writers(settings.await_writers, recorded);
  } catch (const std::invalid_argument& e) {
    throw app::ConfigError(e.what());
  }
  if (settings.await_heartbeats > 0 &&
      std::find(recorded.begin(), recorded.end(), dds::topics::kHeartbeat.spec.name) == recorded.end())
    throw app::ConfigError("--await-heartbeats: fzm/system/heartbeat is not recorded (--include/--exclude)");
  std::unique_ptr<Recorder> recorder;
  try {
    recorder = std::make_unique<Recorder>(participant, options);
  } catch (const std::invalid_argument& e) {
    throw app::ConfigError(e.what());
  } catch (const StoreError& e) {
    throw app::ConfigError(std::string("--output: ") + e.what());
  }
  // Indexed as the recorder's topics (the same selection, in its order).
  recorded.clear();
  for (const auto& t : recorder->topics()) recorded.push_back(t.name);
  const auto heartbeats = static_cast<std::size_t>(settings.await_heartbeats);
  auto still_waiting = [&] {
    auto out = still_awaited(awaited, recorded, recorder->matched_per_topic());
    if (const auto heard = recorder->heartbeats_heard(); heard < heartbeats)
      out += (out.empty() ? "" : ", ") + std::string("heartbeats from ") + std::to_string(heard) + " of " +
             std::to_string(heartbeats) + " processes";
    return out;
  };
  const auto start = std::chrono::steady_clock::now();
  const auto deadline = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(settings.duration_s));
  int code = 0;
  auto last_report = start;
  auto last_status = start;
  // Ready: every awaited reader has matched its writers. Until then the
  // counts are checked every 10 ms, and the status goes out the moment they
  // are met, so whoever waits for it (fzm-sim --await-logger) starts at once.
  std::string waiting = still_waiting();
  bool ready = waiting.empty();
  if (ready && (!awaited.empty() || heartbeats > 0)) spdlog::info("ready: every awaited writer matched");
  publish_status(*recorder, ready);
  while (!shutdown.requested()) {
    auto wait = std::chrono::milliseconds(ready ? 200 : 10);
    if (settings.duration_s > 0) {
      const auto now = std::chrono::steady_clock::now();
      if (now >= deadline) break;
      wait = std::min(wait, std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now) +
                                std::chrono::milliseconds(1));
    }
    if (shutdown.wait_for(wait)) break;
    if (const auto error = recorder->store_error(); !error.empty()) {
      spdlog::error("recording failed: {}", error);
      code = 1;
      break;
    }
    if (!ready) {
      waiting = still_waiting();
      if (waiting.empty()) {
        ready = true;
        spdlog::info("ready: every awaited writer matched after {:.3f} s",
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        last_status = std::chrono::steady_clock::now();
        publish_status(*recorder, ready);
        continue;
      }
    }
    if (std::chrono::steady_clock::now() - last_status >= std::chrono::seconds(1)) {
      last_status = std::chrono::steady_clock::now();
      publish_status(*recorder, ready);
    }
    if (std::chrono::steady_clock::now() - last_report >= std::chrono::seconds(5)) {
      last_report = std::chrono::steady_clock::now();
      const auto stats = recorder->stats();
      spdlog::info("{} samples committed in {} batches, {} writers matched", stats.committed, stats.batches,
                   recorder->matched());
      if (!ready) spdlog::warn("not ready yet: waiting for {}", waiting);
    }
  }
  if (!ready) spdlog::warn("stopped before it was ready: still waiting for {}", waiting);
  try {
    recorder->stop();
  } catch (const StoreError& e) {
    spdlog::error("recording failed: {}", e.what());
    code = 1;
  }
  publish_status(*recorder, ready);  // the final counts, for late joiners too
  // The final counts must reach the readers already matched before the
  // participant goes: deleting it right after the write can drop a sample
  // still unacknowledged (seen once in the conformance kit's exit.sigterm
  // clause, which reads "the last status counts every sample"). Bounded, so
  // a reader that vanished cannot hold the exit up.
  status_writer.native().wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0));
  const auto stats = recorder->stats();
  summary << summary_table(recorder->topics(), stats);
  for (const auto& f : stats.files) summary << "file: " << f << "\n";
  summary.flush();
  return code;
}

void LoggerService::configure(app::ServiceContext&) {
  recorder_options(settings_);
}

int LoggerService::run(app::ServiceContext& context) {
  return record_until(context.participant, context.shutdown, settings_, std::cout);
}

}  // namespace fzm::logger
