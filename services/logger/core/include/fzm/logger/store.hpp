#pragma once
// The recording database: SQLite in WAL mode, fed by one writer thread that
// commits batched transactions through prepared statements. The schema is
// documented in docs/logger.md and created by create_schema().
//
// Loss bound: a sample handed to push() is committed at most
// `batch_max_age` plus one commit after it arrives while the writer keeps
// up; at most `queue_limit + batch_max_samples` samples are ever held in
// memory (push() blocks beyond that, so the reliable DDS readers throttle
// their writers rather than the logger dropping anything). A SIGKILL loses
// only those; every committed batch survives (WAL, synchronous=NORMAL).

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "fzm/logger/progress.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace fzm::logger {

// A database that cannot be opened, created or written; names the file.
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kSchemaVersion = 1;

// A topic as stored: name, type and QoS (the DDS layer fills it from the
// catalogue; the core knows no DDS type).
struct TopicInfo {
  std::string name;
  std::string type_name;
  std::string idl_file;
  bool keyed = false;
  std::string qos;  // one-line description, e.g. "reliable, volatile, keep-last 1"
  bool reliable = true;
  bool transient_local = false;
  int depth = 1;  // 0 = keep-all
  std::int64_t deadline_ms = 0;
  std::int64_t liveliness_lease_ms = 0;
};

// A type as stored: its self-contained IDL text (OMG IDL, "omgidl").
struct TypeInfo {
  std::string name;
  std::string idl_file;
  std::string idl_text;
};

using Guid = std::array<std::uint8_t, 16>;

struct Sample {
  std::uint32_t topic = 0;          // index into the store's topic list
  std::int64_t log_time_ns = 0;     // reception, CLOCK_REALTIME
  std::int64_t source_time_ns = 0;  // the writer's source timestamp
  Guid writer_guid{};
  std::uint64_t sequence_number = 0;  // the writer's RTPS sequence number
  std::vector<std::uint8_t> data;     // serialized CDR with its encapsulation header
};

// Thin RAII handle on one SQLite connection.
class Database {
 public:
  enum class Mode { kCreate, kReadWrite, kReadOnly };
  Database(const std::string& path, Mode mode);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  void exec(const std::string& sql);
  sqlite3* handle() { return db_; }
  const std::string& path() const { return path_; }
  [[noreturn]] void fail(const std::string& what) const;

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

// A prepared statement, reset after each step.
class Statement {
 public:
  Statement(Database& db, const std::string& sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement& bind(int index, std::int64_t v);
  Statement& bind(int index, const std::string& v);
  Statement& bind_blob(int index, const void* data, std::size_t size);
  Statement& bind_null(int index);
  // True while a row is available.
  bool step();
  void reset();
  void run() {
    step();
    reset();
  }
  std::int64_t column_int(int i) const;
  bool column_is_null(int i) const;
  std::string column_text(int i) const;
  std::vector<std::uint8_t> column_blob(int i) const;
  const std::uint8_t* column_blob_data(int i, std::size_t& size) const;

 private:
  Database& db_;
  sqlite3_stmt* stmt_ = nullptr;
};

// Creates the tables and indexes (idempotent) and sets WAL mode.
void create_schema(Database& db);
// Stores topics (ids 1..n in order), types and meta rows of a new file.
void write_catalogue(Database& db, const std::vector<TopicInfo>& topics, const std::vector<TypeInfo>& types,
                     const std::map<std::string, std::string>& meta);

struct StoreOptions {
  std::string path;   // the file, or the pattern base when splitting
  std::string label;  // free text stored in meta
  std::size_t batch_max_samples = 10000;
  std::chrono::milliseconds batch_max_age{20};
  std::size_t queue_limit = 10000;      // samples waiting beyond which push() blocks
  std::uint64_t split_bytes = 0;        // 0: never split by size
  std::chrono::seconds split_after{0};  // 0: never split by duration
  // Non-empty: keep the samples taken and committed in this file as they
  // change (progress.hpp), readable after a crash.
  std::string progress_file;
  // When the file exists (a restarted logger's): false refuses to start;
  // true keeps it and records into the first free "run.1.db", "run.2.db"…,
  // whose meta row "follows" names the file kept.
  bool next_if_exists = false;
};

// The first of "run.1.db", "run.2.db", … (for `path` "run.db") that does not exist.
std::string next_free_path(const std::string& path);

// The file name of part `index` of a split recording: "run.db" -> "run_000.db".
std::string part_path(const std::string& base, int index);

class StoreWriter {
 public:
  struct TopicCounts {
    std::uint64_t samples = 0;  // committed
    std::uint64_t lost = 0;     // DDS sample-lost total
  };
  struct Stats {
    std::vector<TopicCounts> topics;
    std::uint64_t committed = 0;
    std::uint64_t batches = 0;
    std::vector<std::string> files;
  };

  // Creates the first file (throws StoreError) and starts the writer thread.
  StoreWriter(StoreOptions options, std::vector<TopicInfo> topics, std::vector<TypeInfo> types);
  ~StoreWriter();
  StoreWriter(const StoreWriter&) = delete;
  StoreWriter& operator=(const StoreWriter&) = delete;

  // Thread-safe; blocks while the queue is full. Ignored after close().
  void push(Sample&& sample);
  // Several at once, in order, under one lock (blocks while full).
  void push(std::vector<Sample>&& samples);
  // Thread-safe: the DDS sample-lost total of a topic (stored with the next batch).
  void note_lost(std::uint32_t topic, std::uint64_t total_lost);
  // Commits what is queued, marks the file closed and stops the thread.
  // Idempotent. Rethrows a writer-thread failure.
  void close();
  Stats stats() const;
  const std::vector<TopicInfo>& topics() const { return topics_; }
  // A writer-thread error (disk full...), empty while healthy.
  std::string error() const;

 private:
  struct File;
  void run();
  void open_part();
  void commit(std::vector<Sample>& batch);
  void finish_part();

  StoreOptions options_;
  std::vector<TopicInfo> topics_;
  std::vector<TypeInfo> types_;

  mutable std::mutex mutex_;  // guards everything below up to the thread
  std::condition_variable data_cv_;
  std::condition_variable space_cv_;
  std::vector<Sample> queue_;
  std::chrono::steady_clock::time_point oldest_{};
  std::vector<std::uint64_t> lost_;
  bool lost_dirty_ = false;
  bool closing_ = false;
  bool closed_ = false;
  std::string error_;
  Stats stats_;

  std::unique_ptr<ProgressFile> progress_;  // when options_.progress_file is set

  // Writer-thread only.
  std::unique_ptr<File> file_;
  int part_ = 0;
  std::thread thread_;
};

// ------------------------------------------------------------ reading back

struct StoredTopic {
  std::int64_t id = 0;
  TopicInfo info;
  std::uint64_t samples = 0;
  std::uint64_t lost = 0;
  std::optional<std::int64_t> first_ns;
  std::optional<std::int64_t> last_ns;
};

struct StoredSample {
  std::int64_t id = 0;
  std::int64_t topic_id = 0;
  std::int64_t log_time_ns = 0;
  std::int64_t source_time_ns = 0;
  Guid writer_guid{};
  std::uint64_t sequence_number = 0;
  const std::uint8_t* data = nullptr;  // valid during the callback only
  std::size_t size = 0;
};

class LogFile {
 public:
  // Opens an existing recording (recovers a WAL left by a crash). Throws
  // StoreError naming the file when it is missing or not a recording.
  explicit LogFile(const std::string& path);

  const std::map<std::string, std::string>& meta() const { return meta_; }
  const std::vector<StoredTopic>& topics() const { return topics_; }
  const std::vector<TypeInfo>& types() const { return types_; }
  const StoredTopic* find_topic(std::string_view name) const;
  const TypeInfo* find_type(std::string_view name) const;
  const std::string& path() const { return db_.path(); }

  // Samples in insertion order (= delivery, = log time order); only `topic_ids` if
  // not empty. The callback returns false to stop.
  void for_each_sample(const std::vector<std::int64_t>& topic_ids,
                       const std::function<bool(const StoredSample&)>& f);
  // Rows actually in the samples table (per topic id).
  std::map<std::int64_t, std::uint64_t> count_rows();

 private:
  Database db_;
  std::map<std::string, std::string> meta_;
  std::vector<StoredTopic> topics_;
  std::vector<TypeInfo> types_;
};

// Wall-clock now in ns (CLOCK_REALTIME), the logger's time base.
std::int64_t now_ns();

}  // namespace fzm::logger
