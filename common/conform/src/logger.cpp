// The logger's contract (docs/logger.md, "Contract"), clause by clause. The
// kit plays the writers: samples on catalogue topics from a participant of
// its own (keep-all writers, so none is replaced before it is delivered),
// heartbeats when a clause needs another process's, and it reads
// fzm/logger/status and fzm/system/heartbeat. The target gets
// `-o FILE --name conform` (and the clause's --await-* options); the file is
// checked through its documented schema (SQLite, "Database schema"), never
// through the project's numbers.
#include "fzm/conform/roles.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <condition_variable>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <spdlog/fmt/fmt.h>

#include "fzm/dds/participant.hpp"
#include "fzm/dds/topics.hpp"

namespace fzm::conform {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
namespace topics = fzm::dds::topics;

constexpr auto kMatchTimeout = 30s;
constexpr const char* kName = "conform";  // the target's --name

// The writers' side and a reader of the logger's status and heartbeats.
class FakeWriters {
 public:
  explicit FakeWriters(int domain)
      : participant_({.domain_id = domain, .name = "logger-test-writers"}),
        status_(participant_, topics::kLoggerStatus,
                [this](const msg::LoggerStatus& s, const dds::SampleMeta&) {
                  std::lock_guard lock(m_);
                  if (s.name() == kName) last_ = s;
                  names_.insert(s.name().to_string());
                  cv_.notify_all();
                }),
        heartbeat_(participant_, topics::kHeartbeat, [this](const msg::Heartbeat& h, const dds::SampleMeta&) {
          std::lock_guard lock(m_);
          heartbeats_.insert(h.name().to_string());
          cv_.notify_all();
        }) {}

  dds::Participant& participant() { return participant_; }

  bool wait(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
    std::unique_lock lock(m_);
    return cv_.wait_for(lock, timeout, pred);
  }
  // Inside wait()'s predicate, or via status().
  const std::optional<msg::LoggerStatus>& last_locked() const { return last_; }
  const std::set<std::string>& heartbeats_locked() const { return heartbeats_; }
  std::optional<msg::LoggerStatus> status() {
    std::lock_guard lock(m_);
    return last_;
  }
  std::set<std::string> status_names() {
    std::lock_guard lock(m_);
    return names_;
  }
  bool status_matched(std::chrono::milliseconds timeout) const {
    return status_.wait_for_matched(1, timeout);
  }

 private:
  dds::Participant participant_;
  std::mutex m_;
  std::condition_variable cv_;
  std::optional<msg::LoggerStatus> last_;
  std::set<std::string> names_;
  std::set<std::string> heartbeats_;
  dds::Reader<msg::LoggerStatus> status_;
  dds::Reader<msg::Heartbeat> heartbeat_;
};

// The per-topic count of a status: samples and writers, or nullopt when the
// topic is not listed.
struct TopicCount {
  std::uint64_t samples = 0, lost = 0, writers = 0;
};
std::optional<TopicCount> count_of(const msg::LoggerStatus& s, const std::string& topic) {
  for (const auto& t : s.topics())
    if (t.topic() == topic) return TopicCount{t.samples(), t.lost(), t.writers()};
  return std::nullopt;
}

class ScratchDir {
 public:
  explicit ScratchDir(int domain)
      : path_(fs::temp_directory_path() /
              fmt::format("fzm-conform-logger-{}-{}", static_cast<long>(::getpid()), domain)) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

// Starts the target recording to `db` and waits for its first status.
void start(ClauseRun& run, FakeWriters& w, const std::string& db, std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"-o", db, "--name", kName};
  args.insert(args.end(), extra.begin(), extra.end());
  run.check().note("the target records to " + db);
  run.start(args);
  const bool heard = w.wait([&] { return w.last_locked().has_value(); }, kMatchTimeout);
  if (!heard) {
    run.check().note(run.describe_child());
    for (const auto& n : w.status_names()) run.check().note("a status named '" + n + "' (not " + kName + ")");
  }
  run.check().require(heard, fmt::format("no fzm/logger/status named '{}' within 30 s", kName));
}

// Writes `n` states (robots r1, r2 alternately) once the logger has matched
// the writer, and 1 s more (a reader on another implementation may learn
// the writer late).
void write_states(ClauseRun& run, dds::Writer<msg::MobileState>& writer, int n) {
  run.check().require(writer.wait_for_matched(1, kMatchTimeout),
                      "the logger's reader of fzm/mobile/state did not match a writer within 30 s");
  std::this_thread::sleep_for(1s);
  for (int i = 0; i < n; ++i) {
    msg::MobileState s;
    s.robot_id(i % 2 == 0 ? "r1" : "r2");
    s.step(static_cast<std::uint64_t>(i / 2));
    s.pose().x_m(0.01 * i);
    writer.write(s);
  }
}

void status_counts_every_sample(ClauseRun& run) {
  FakeWriters w(run.domain());
  ScratchDir dir(run.domain());
  const auto db = dir.file("rec.db");
  dds::Writer<msg::MobileState> states(w.participant(), topics::kMobileState, {.depth = 0});
  dds::Writer<msg::RangeScan> scans(w.participant(), topics::kRangeScan, {.depth = 0});
  start(run, w, db);
  auto& c = run.check();
  write_states(run, states, 400);
  c.require(scans.wait_for_matched(1, kMatchTimeout), "fzm/mobile/scan not matched within 30 s");
  for (int i = 0; i < 100; ++i) {
    msg::RangeScan s;
    s.robot_id("r1");
    s.step(static_cast<std::uint64_t>(i));
    s.ranges_m(std::vector<float>(16, 1.0f));
    scans.write(s);
  }
  const bool counted = w.wait(
      [&] {
        const auto& s = w.last_locked();
        const auto st = count_of(*s, "fzm/mobile/state"), sc = count_of(*s, "fzm/mobile/scan");
        return st && sc && st->samples == 400 && sc->samples == 100;
      },
      20s);
  const auto s = *w.status();
  const auto st = count_of(s, "fzm/mobile/state"), sc = count_of(s, "fzm/mobile/scan");
  c.expect(counted,
           fmt::format("within 20 s the status counts {} states (400 written) and {} scans (100 written)",
                       st ? static_cast<long long>(st->samples) : -1LL,
                       sc ? static_cast<long long>(sc->samples) : -1LL));
  c.expect(s.committed() >= 500u,
           fmt::format("committed = {}, fewer than the 500 samples written", s.committed()));
  c.expect(s.lost() == 0u, fmt::format("lost = {}", s.lost()));
  c.expect(s.file() == db, fmt::format("the status names file '{}', the target writes '{}'", s.file(), db));
  if (st)
    c.expect(st->writers == 1u,
             fmt::format("{} writer(s) matched on fzm/mobile/state, one writes it", st->writers));
  c.note(fmt::format("status: committed {}, batches {}, lost {}", s.committed(), s.batches(), s.lost()));
}

void ready_once_awaited_writers_match(ClauseRun& run) {
  FakeWriters w(run.domain());
  ScratchDir dir(run.domain());
  start(run, w, dir.file("ready.db"), {"--await-writers", "fzm/mobile/scan=1", "--await-heartbeats", "2"});
  auto& c = run.check();
  const auto first = *w.status();
  c.expect(!first.ready(), "ready before any writer of fzm/mobile/scan (--await-writers fzm/mobile/scan=1)");
  const auto scan_count = count_of(first, "fzm/mobile/scan");
  c.expect(scan_count && scan_count->writers == 0u,
           "the first status does not list fzm/mobile/scan with 0 writers");
  dds::Writer<msg::RangeScan> scan(w.participant(), topics::kRangeScan);
  c.require(scan.wait_for_matched(1, kMatchTimeout), "fzm/mobile/scan not matched within 30 s");
  const bool early = w.wait([&] { return w.last_locked()->ready(); }, 1500ms);
  c.expect(!early, "ready with heartbeats from one process only (--await-heartbeats 2)");
  dds::Writer<msg::Heartbeat> heartbeat(w.participant(), topics::kHeartbeat);
  c.require(heartbeat.wait_for_matched(1, kMatchTimeout), "fzm/system/heartbeat not matched within 30 s");
  std::this_thread::sleep_for(1s);
  msg::Heartbeat hb;
  hb.name("conform-writer");
  hb.pid(static_cast<std::int32_t>(::getpid()));
  hb.state(msg::SERVICE_RUNNING);
  bool ready = false;
  for (int i = 0; i < 20 && !ready; ++i) {  // 2 Hz, as a process does
    heartbeat.write(hb);
    ready = w.wait([&] { return w.last_locked()->ready(); }, 500ms);
  }
  c.expect(ready, "not ready within 10 s of the second process's heartbeats and the scan writer's match");
  if (ready) {
    const auto n = count_of(*w.status(), "fzm/mobile/scan");
    c.expect(n && n->writers == 1u, "the ready status does not count the scan writer");
  }
}

void heartbeat(ClauseRun& run) {
  FakeWriters w(run.domain());
  ScratchDir dir(run.domain());
  start(run, w, dir.file("hb.db"));
  const bool heard = w.wait([&] { return !w.heartbeats_locked().empty(); }, 5s);
  run.check().expect(heard, "no fzm/system/heartbeat within 5 s (the contract: 2 Hz)");
}

// A clean stop: SIGTERM after 200 samples; exit 0 within 10 s.
void sigterm_after_samples(ClauseRun& run, FakeWriters& w, const std::string& db) {
  dds::Writer<msg::MobileState> states(w.participant(), topics::kMobileState, {.depth = 0});
  start(run, w, db);
  write_states(run, states, 200);
  std::this_thread::sleep_for(500ms);  // in transit
  run.child().signal_group(SIGTERM);
  const auto status = run.child().wait_for(10s);
  run.check().require(status.has_value(), "still running 10 s after SIGTERM");
  run.check().expect(status->success(), "after SIGTERM: " + status->describe() + " (expected exit status 0)");
}

void stops_on_sigterm_with_everything_committed(ClauseRun& run) {
  FakeWriters w(run.domain());
  ScratchDir dir(run.domain());
  sigterm_after_samples(run, w, dir.file("term.db"));
  // The status published once more when it stops.
  const bool counted = w.wait(
      [&] {
        const auto n = count_of(*w.last_locked(), "fzm/mobile/state");
        return n && n->samples == 200;
      },
      2s);
  const auto n = count_of(*w.status(), "fzm/mobile/state");
  run.check().expect(counted, fmt::format("the last status counts {} states, 200 were written before SIGTERM",
                                          n ? static_cast<long long>(n->samples) : -1LL));
}

// One value of a query, as text; nullopt when it gives no row.
std::optional<std::string> query(sqlite3* db, const std::string& sql) {
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) return std::nullopt;
  std::optional<std::string> out;
  if (sqlite3_step(st) == SQLITE_ROW) {
    const auto* text = sqlite3_column_text(st, 0);
    out = text ? reinterpret_cast<const char*>(text) : "";
  }
  sqlite3_finalize(st);
  return out;
}

void file_holds_every_sample(ClauseRun& run) {
  FakeWriters w(run.domain());
  ScratchDir dir(run.domain());
  const auto path = dir.file("file.db");
  sigterm_after_samples(run, w, path);
  auto& c = run.check();
  c.require(fs::exists(path), "no file at -o " + path);
  sqlite3* db = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr);
  struct Close {
    sqlite3* db;
    ~Close() { sqlite3_close(db); }
  } close{db};
  c.require(rc == SQLITE_OK, "the file is not an SQLite database");
  const auto v = [&](const std::string& sql) { return query(db, sql).value_or("(none)"); };
  c.expect(v("SELECT value FROM meta WHERE key = 'format'") == "fzm-logger",
           "meta.format is '" + v("SELECT value FROM meta WHERE key = 'format'") + "', not 'fzm-logger'");
  c.expect(
      v("SELECT value FROM meta WHERE key = 'schema_version'") == "1",
      "meta.schema_version is '" + v("SELECT value FROM meta WHERE key = 'schema_version'") + "', not 1");
  c.expect(query(db, "SELECT value FROM meta WHERE key = 'ended_ns'").has_value(),
           "no meta.ended_ns after a clean stop");
  const std::string topic = "(SELECT id FROM topics WHERE name = 'fzm/mobile/state')";
  c.expect(v("SELECT type_name FROM topics WHERE name = 'fzm/mobile/state'") == "fzm::msg::MobileState",
           "topics: fzm/mobile/state's type_name is '" +
               v("SELECT type_name FROM topics WHERE name = 'fzm/mobile/state'") + "'");
  c.expect(v("SELECT sample_count FROM topics WHERE name = 'fzm/mobile/state'") == "200",
           "topics.sample_count of fzm/mobile/state is " +
               v("SELECT sample_count FROM topics WHERE name = 'fzm/mobile/state'") + ", 200 were written");
  c.expect(v("SELECT count(*) FROM samples WHERE topic_id = " + topic) == "200",
           "samples holds " + v("SELECT count(*) FROM samples WHERE topic_id = " + topic) +
               " rows of fzm/mobile/state, 200 were written");
  c.expect(v("SELECT count(DISTINCT sequence_number) FROM samples WHERE topic_id = " + topic) == "200" &&
               v("SELECT max(sequence_number) FROM samples WHERE topic_id = " + topic) == "200",
           "the rows' RTPS sequence numbers are not 1..200");
  c.expect(v("SELECT length(idl_text) > 0 FROM types WHERE name = 'fzm::msg::MobileState'") == "1",
           "types holds no IDL text for fzm::msg::MobileState");
  c.expect(v("SELECT count(*) FROM samples WHERE topic_id = " + topic + " AND length(data) < 8") == "0",
           "a row's data is shorter than a CDR header and a key");
}

void bad_usage_refused(ClauseRun& run) {
  ScratchDir dir(run.domain());
  auto& c = run.check();
  const auto existing = dir.file("existing.db");
  { std::ofstream(existing) << "a recording"; }
  const auto refused = [&](const std::vector<std::string>& args, const std::string& what) {
    run.start(args);
    const auto status = run.child().wait_for(20s);
    c.require(status.has_value(), "still running 20 s after " + what);
    c.expect(!status->signaled && status->code == 2,
             what + ": " + status->describe() + " (the contract: exit status 2)");
  };
  refused({"-o", existing, "--name", kName}, "-o naming a file that exists");
  std::ifstream in(existing);
  std::string text;
  std::getline(in, text);
  c.expect(text == "a recording", "the existing file was overwritten");
  refused({"-o", dir.file("bad.db"), "--name", kName, "--await-writers", "fzm/mobile/scan=x"},
          "--await-writers fzm/mobile/scan=x (no count)");
}

}  // namespace

std::vector<Clause> logger_clauses() {
  return {
      {"status.counts",
       "fzm/logger/status (keyed by --name) counts every sample committed, per topic and in all, names the "
       "file, the writers matched, and no loss",
       status_counts_every_sample},
      {"status.ready",
       "with --await-writers TOPIC=N and --await-heartbeats H: ready only once N writers matched and "
       "heartbeats from H processes came",
       ready_once_awaited_writers_match},
      {"heartbeat", "fzm/system/heartbeat at 2 Hz: one within 5 s", heartbeat},
      {"exit.sigterm", "SIGTERM: exit status 0 within 10 s, and the last status counts every sample received",
       stops_on_sigterm_with_everything_committed},
      {"file.schema",
       "after a clean stop the -o file is the documented SQLite schema (format fzm-logger, schema_version 1, "
       "ended_ns): one row per sample, counts equal, sequence numbers 1..n, the type's IDL",
       file_holds_every_sample},
      {"exit.bad-usage",
       "-o naming a file that exists (left as it was) or a bad --await-writers count: exit status 2",
       bad_usage_refused},
  };
}

}  // namespace fzm::conform
