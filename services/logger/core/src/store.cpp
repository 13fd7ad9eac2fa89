#include "fzm/logger/store.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>

namespace fzm::logger {

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// ----------------------------------------------------------------- Database

Database::Database(const std::string& path, Mode mode) : path_(path) {
  int flags = SQLITE_OPEN_NOMUTEX;
  switch (mode) {
    case Mode::kCreate:
      flags |= SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
      break;
    case Mode::kReadWrite:
      flags |= SQLITE_OPEN_READWRITE;
      break;
    case Mode::kReadOnly:
      flags |= SQLITE_OPEN_READONLY;
      break;
  }
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string msg = db_ != nullptr ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError(path + ": cannot open: " + msg);
  }
  sqlite3_busy_timeout(db_, 2000);
}

Database::~Database() {
  sqlite3_close(db_);
}

void Database::fail(const std::string& what) const {
  throw StoreError(path_ + ": " + what + ": " + sqlite3_errmsg(db_));
}

void Database::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err != nullptr ? err : "?";
    sqlite3_free(err);
    throw StoreError(path_ + ": " + msg + " (in: " + sql.substr(0, 60) + ")");
  }
}

Statement::Statement(Database& db, const std::string& sql) : db_(db) {
  if (sqlite3_prepare_v3(db.handle(), sql.c_str(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT,
                         &stmt_, nullptr) != SQLITE_OK) {
    db.fail("cannot prepare '" + sql.substr(0, 60) + "'");
  }
}

Statement::~Statement() {
  sqlite3_finalize(stmt_);
}

Statement& Statement::bind(int index, std::int64_t v) {
  sqlite3_bind_int64(stmt_, index, v);
  return *this;
}
Statement& Statement::bind(int index, const std::string& v) {
  sqlite3_bind_text(stmt_, index, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  return *this;
}
Statement& Statement::bind_blob(int index, const void* data, std::size_t size) {
  sqlite3_bind_blob(stmt_, index, data, static_cast<int>(size), SQLITE_STATIC);
  return *this;
}
Statement& Statement::bind_null(int index) {
  sqlite3_bind_null(stmt_, index);
  return *this;
}
bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  db_.fail("step failed");
}
void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}
std::int64_t Statement::column_int(int i) const {
  return sqlite3_column_int64(stmt_, i);
}
bool Statement::column_is_null(int i) const {
  return sqlite3_column_type(stmt_, i) == SQLITE_NULL;
}
std::string Statement::column_text(int i) const {
  const auto* p = sqlite3_column_text(stmt_, i);
  return p == nullptr ? std::string() : std::string(reinterpret_cast<const char*>(p));
}
const std::uint8_t* Statement::column_blob_data(int i, std::size_t& size) const {
  const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt_, i));
  size = static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i));
  return p;
}
std::vector<std::uint8_t> Statement::column_blob(int i) const {
  std::size_t n = 0;
  const auto* p = column_blob_data(i, n);
  return p == nullptr ? std::vector<std::uint8_t>() : std::vector<std::uint8_t>(p, p + n);
}

// ------------------------------------------------------------------- schema

void create_schema(Database& db) {
  db.exec("PRAGMA journal_mode=WAL");
  db.exec("PRAGMA synchronous=NORMAL");
  db.exec(R"sql(
    CREATE TABLE IF NOT EXISTS meta (
      key   TEXT PRIMARY KEY,
      value TEXT NOT NULL);
    CREATE TABLE IF NOT EXISTS types (
      name     TEXT PRIMARY KEY,
      idl_file TEXT NOT NULL,
      encoding TEXT NOT NULL DEFAULT 'omgidl',
      idl_text TEXT NOT NULL);
    CREATE TABLE IF NOT EXISTS topics (
      id                  INTEGER PRIMARY KEY,
      name                TEXT NOT NULL UNIQUE,
      type_name           TEXT NOT NULL REFERENCES types(name),
      keyed               INTEGER NOT NULL,
      qos                 TEXT NOT NULL,
      reliable            INTEGER NOT NULL,
      transient_local     INTEGER NOT NULL,
      depth               INTEGER NOT NULL,
      deadline_ms         INTEGER NOT NULL,
      liveliness_lease_ms INTEGER NOT NULL,
      sample_count        INTEGER NOT NULL DEFAULT 0,
      lost_count          INTEGER NOT NULL DEFAULT 0,
      first_time_ns       INTEGER,
      last_time_ns        INTEGER);
    CREATE TABLE IF NOT EXISTS writers (
      id       INTEGER PRIMARY KEY,
      guid     BLOB NOT NULL UNIQUE,
      topic_id INTEGER NOT NULL REFERENCES topics(id));
    CREATE TABLE IF NOT EXISTS samples (
      id              INTEGER PRIMARY KEY,
      topic_id        INTEGER NOT NULL REFERENCES topics(id),
      log_time_ns     INTEGER NOT NULL,
      source_time_ns  INTEGER NOT NULL,
      writer_id       INTEGER NOT NULL REFERENCES writers(id),
      sequence_number INTEGER NOT NULL,
      data            BLOB NOT NULL);
    CREATE INDEX IF NOT EXISTS samples_by_topic_time ON samples(topic_id, log_time_ns);
    CREATE INDEX IF NOT EXISTS samples_by_time ON samples(log_time_ns);
  )sql");
}

void write_catalogue(Database& db, const std::vector<TopicInfo>& topics, const std::vector<TypeInfo>& types,
                     const std::map<std::string, std::string>& meta) {
  db.exec("BEGIN");
  Statement type_stmt(db, "INSERT OR REPLACE INTO types(name, idl_file, idl_text) VALUES(?,?,?)");
  for (const auto& t : types) type_stmt.bind(1, t.name).bind(2, t.idl_file).bind(3, t.idl_text).run();
  Statement topic_stmt(
      db,
      "INSERT INTO topics(id, name, type_name, keyed, qos, reliable, transient_local, depth, "
      "deadline_ms, liveliness_lease_ms) VALUES(?,?,?,?,?,?,?,?,?,?)");
  std::int64_t id = 1;
  for (const auto& t : topics) {
    topic_stmt.bind(1, id++)
        .bind(2, t.name)
        .bind(3, t.type_name)
        .bind(4, std::int64_t{t.keyed})
        .bind(5, t.qos)
        .bind(6, std::int64_t{t.reliable})
        .bind(7, std::int64_t{t.transient_local})
        .bind(8, std::int64_t{t.depth})
        .bind(9, t.deadline_ms)
        .bind(10, t.liveliness_lease_ms)
        .run();
  }
  Statement meta_stmt(db, "INSERT OR REPLACE INTO meta(key, value) VALUES(?,?)");
  for (const auto& [k, v] : meta) meta_stmt.bind(1, k).bind(2, v).run();
  db.exec("COMMIT");
}

std::string part_path(const std::string& base, int index) {
  std::filesystem::path p(base);
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, "_%03d", index);
  const auto name = p.stem().string() + suffix + p.extension().string();
  return (p.parent_path() / name).string();
}

// ------------------------------------------------------------- StoreWriter

struct StoreWriter::File {
  Database db;
  Statement insert_sample;
  Statement insert_writer;
  Statement update_topic;
  Statement set_meta;
  std::map<Guid, std::int64_t> writer_ids;
  std::int64_t next_writer_id = 1;
  std::vector<std::uint64_t> committed;  // per topic, this part
  std::vector<std::uint64_t> lost_stored;
  std::uint64_t bytes = 0;
  std::chrono::steady_clock::time_point opened = std::chrono::steady_clock::now();

  explicit File(const std::string& path, std::size_t topic_count)
      : db(path, Database::Mode::kCreate),
        insert_sample(
            db, (create_schema(db),
                 "INSERT INTO samples(topic_id, log_time_ns, source_time_ns, writer_id, sequence_number, "
                 "data) VALUES(?,?,?,?,?,?)")),
        insert_writer(db, "INSERT INTO writers(id, guid, topic_id) VALUES(?,?,?)"),
        update_topic(db,
                     "UPDATE topics SET sample_count = sample_count + ?2, lost_count = ?3, "
                     "first_time_ns = coalesce(first_time_ns, ?4), last_time_ns = coalesce(?5, last_time_ns) "
                     "WHERE id = ?1"),
        set_meta(db, "INSERT OR REPLACE INTO meta(key, value) VALUES(?,?)"),
        committed(topic_count, 0),
        lost_stored(topic_count, 0) {}
};

StoreWriter::StoreWriter(StoreOptions options, std::vector<TopicInfo> topics, std::vector<TypeInfo> types)
    : options_(std::move(options)), topics_(std::move(topics)), types_(std::move(types)) {
  if (options_.batch_max_samples == 0) options_.batch_max_samples = 1;
  if (options_.queue_limit == 0) options_.queue_limit = 1;
  lost_.assign(topics_.size(), 0);
  stats_.topics.assign(topics_.size(), {});
  open_part();  // on the caller's thread: a bad path is reported to the caller
  queue_.reserve(options_.queue_limit);
  thread_ = std::thread([this] { run(); });
}

StoreWriter::~StoreWriter() {
  try {
    close();
  } catch (const std::exception&) {
    // close() already stored the error; a destructor must not throw.
  }
}

void StoreWriter::open_part() {
  const bool splitting = options_.split_bytes > 0 || options_.split_after.count() > 0;
  const auto path = splitting ? part_path(options_.path, part_) : options_.path;
  if (std::filesystem::exists(path))
    throw StoreError(path + ": already exists (refusing to overwrite a recording)");
  file_ = std::make_unique<File>(path, topics_.size());
  std::map<std::string, std::string> meta{
      {"format", "fzm-logger"},
      {"schema_version", std::to_string(kSchemaVersion)},
      {"label", options_.label},
      {"part", std::to_string(part_)},
      {"started_ns", std::to_string(now_ns())},
      {"batch_max_samples", std::to_string(options_.batch_max_samples)},
      {"batch_max_age_ms", std::to_string(options_.batch_max_age.count())},
  };
  write_catalogue(file_->db, topics_, types_, meta);
  std::lock_guard lock(mutex_);
  stats_.files.push_back(path);
}

void StoreWriter::finish_part() {
  if (!file_) return;
  file_->set_meta.bind(1, std::string("ended_ns")).bind(2, std::to_string(now_ns())).run();
  // Leave a self-contained file: fold the WAL back in on a clean close.
  sqlite3_wal_checkpoint_v2(file_->db.handle(), nullptr, SQLITE_CHECKPOINT_TRUNCATE, nullptr, nullptr);
  file_.reset();
}

void StoreWriter::push(Sample&& sample) {
  std::unique_lock lock(mutex_);
  space_cv_.wait(lock, [&] { return queue_.size() < options_.queue_limit || closing_; });
  if (closing_) return;
  const bool was_empty = queue_.empty();
  if (was_empty) oldest_ = std::chrono::steady_clock::now();
  queue_.push_back(std::move(sample));
  // Wake the writer when the queue starts (it then waits for the batch age)
  // and when a batch is full.
  if (was_empty || queue_.size() >= options_.batch_max_samples) data_cv_.notify_one();
}

void StoreWriter::push(std::vector<Sample>&& samples) {
  std::size_t next = 0;
  while (next < samples.size()) {
    std::unique_lock lock(mutex_);
    space_cv_.wait(lock, [&] { return queue_.size() < options_.queue_limit || closing_; });
    if (closing_) return;
    const bool was_empty = queue_.empty();
    if (was_empty) oldest_ = std::chrono::steady_clock::now();
    const auto room = std::min(options_.queue_limit - queue_.size(), samples.size() - next);
    for (std::size_t k = 0; k < room; ++k) queue_.push_back(std::move(samples[next++]));
    if (was_empty || queue_.size() >= options_.batch_max_samples) data_cv_.notify_one();
  }
}

void StoreWriter::note_lost(std::uint32_t topic, std::uint64_t total_lost) {
  std::lock_guard lock(mutex_);
  if (topic >= lost_.size() || total_lost <= lost_[topic]) return;
  lost_[topic] = total_lost;
  lost_dirty_ = true;
}

void StoreWriter::run() {
  std::vector<Sample> batch;
  batch.reserve(options_.batch_max_samples);
  for (;;) {
    bool stop = false;
    {
      std::unique_lock lock(mutex_);
      for (;;) {
        if (closing_) break;
        if (queue_.size() >= options_.batch_max_samples) break;
        if (!queue_.empty() && std::chrono::steady_clock::now() - oldest_ >= options_.batch_max_age) break;
        if (queue_.empty() && lost_dirty_) break;
        if (queue_.empty()) {
          data_cv_.wait(lock);
        } else {
          data_cv_.wait_until(lock, oldest_ + options_.batch_max_age);
        }
      }
      stop = closing_ && queue_.empty();
      const auto n = std::min(queue_.size(), options_.batch_max_samples);
      batch.assign(std::make_move_iterator(queue_.begin()),
                   std::make_move_iterator(queue_.begin() + static_cast<std::ptrdiff_t>(n)));
      queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(n));
      if (!queue_.empty()) oldest_ = std::chrono::steady_clock::now();
      lost_dirty_ = false;
    }
    space_cv_.notify_all();
    try {
      commit(batch);
    } catch (const std::exception& e) {
      std::lock_guard lock(mutex_);
      error_ = e.what();
      closing_ = true;  // stop accepting; push() returns at once from now on
      queue_.clear();
      space_cv_.notify_all();
      return;
    }
    batch.clear();
    if (stop) break;
  }
  try {
    finish_part();
  } catch (const std::exception& e) {
    std::lock_guard lock(mutex_);
    error_ = e.what();
  }
}

void StoreWriter::commit(std::vector<Sample>& batch) {
  auto& f = *file_;
  std::vector<std::uint64_t> lost;
  {
    std::lock_guard lock(mutex_);
    lost = lost_;
  }
  const auto n_topics = topics_.size();
  std::vector<std::uint64_t> added(n_topics, 0);
  std::vector<std::int64_t> first(n_topics, 0);
  std::vector<std::int64_t> last(n_topics, 0);
  f.db.exec("BEGIN");
  for (const auto& s : batch) {
    auto [it, inserted] = f.writer_ids.try_emplace(s.writer_guid, f.next_writer_id);
    if (inserted) {
      ++f.next_writer_id;
      f.insert_writer.bind(1, it->second)
          .bind_blob(2, s.writer_guid.data(), s.writer_guid.size())
          .bind(3, std::int64_t{s.topic} + 1)
          .run();
    }
    f.insert_sample.bind(1, std::int64_t{s.topic} + 1)
        .bind(2, s.log_time_ns)
        .bind(3, s.source_time_ns)
        .bind(4, it->second)
        .bind(5, static_cast<std::int64_t>(s.sequence_number))
        .bind_blob(6, s.data.data(), s.data.size())
        .run();
    if (added[s.topic]++ == 0) first[s.topic] = s.log_time_ns;
    last[s.topic] = s.log_time_ns;
    f.bytes += s.data.size() + 48;
  }
  for (std::size_t t = 0; t < n_topics; ++t) {
    if (added[t] == 0 && lost[t] == f.lost_stored[t]) continue;
    f.update_topic.bind(1, static_cast<std::int64_t>(t) + 1)
        .bind(2, static_cast<std::int64_t>(added[t]))
        .bind(3, static_cast<std::int64_t>(lost[t]));
    if (added[t] > 0) f.update_topic.bind(4, first[t]).bind(5, last[t]);  // else NULL: times unchanged
    f.update_topic.run();
  }
  f.db.exec("COMMIT");
  f.lost_stored = lost;
  {
    std::lock_guard lock(mutex_);
    for (std::size_t t = 0; t < n_topics; ++t) {
      stats_.topics[t].samples += added[t];
      stats_.topics[t].lost = lost[t];
    }
    stats_.committed += batch.size();
    if (!batch.empty()) ++stats_.batches;
  }
  const bool by_size = options_.split_bytes > 0 && f.bytes >= options_.split_bytes;
  const bool by_time =
      options_.split_after.count() > 0 && std::chrono::steady_clock::now() - f.opened >= options_.split_after;
  if ((by_size || by_time) && !batch.empty()) {
    finish_part();
    ++part_;
    open_part();
    // The new part carries the loss totals from here on.
    file_->lost_stored.assign(n_topics, 0);
  }
}

void StoreWriter::close() {
  {
    std::lock_guard lock(mutex_);
    if (closed_) {
      if (!error_.empty()) throw StoreError(error_);
      return;
    }
    closed_ = true;
    closing_ = true;
  }
  data_cv_.notify_all();
  space_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(mutex_);
  if (!error_.empty()) throw StoreError(error_);
}

StoreWriter::Stats StoreWriter::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

std::string StoreWriter::error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

// ----------------------------------------------------------------- LogFile

namespace {
Database::Mode open_mode(const std::string& path) {
  if (!std::filesystem::exists(path)) throw StoreError(path + ": no such file");
  // Read-write lets SQLite recover the WAL of a logger that was killed.
  return ::access(path.c_str(), W_OK) == 0 ? Database::Mode::kReadWrite : Database::Mode::kReadOnly;
}
}  // namespace

LogFile::LogFile(const std::string& path) : db_(path, open_mode(path)) {
  try {
    Statement meta(db_, "SELECT key, value FROM meta");
    while (meta.step()) meta_[meta.column_text(0)] = meta.column_text(1);
  } catch (const StoreError&) {
    throw StoreError(path + ": not an fzm-logger recording (no meta table)");
  }
  if (meta_["format"] != "fzm-logger") throw StoreError(path + ": not an fzm-logger recording");
  Statement types(db_, "SELECT name, idl_file, idl_text FROM types ORDER BY name");
  while (types.step()) types_.push_back({types.column_text(0), types.column_text(1), types.column_text(2)});
  Statement topics(
      db_,
      "SELECT id, name, type_name, keyed, qos, reliable, transient_local, depth, deadline_ms, "
      "liveliness_lease_ms, sample_count, lost_count, first_time_ns, last_time_ns FROM topics ORDER BY id");
  while (topics.step()) {
    StoredTopic t;
    t.id = topics.column_int(0);
    t.info.name = topics.column_text(1);
    t.info.type_name = topics.column_text(2);
    t.info.keyed = topics.column_int(3) != 0;
    t.info.qos = topics.column_text(4);
    t.info.reliable = topics.column_int(5) != 0;
    t.info.transient_local = topics.column_int(6) != 0;
    t.info.depth = static_cast<int>(topics.column_int(7));
    t.info.deadline_ms = topics.column_int(8);
    t.info.liveliness_lease_ms = topics.column_int(9);
    t.samples = static_cast<std::uint64_t>(topics.column_int(10));
    t.lost = static_cast<std::uint64_t>(topics.column_int(11));
    if (!topics.column_is_null(12)) t.first_ns = topics.column_int(12);
    if (!topics.column_is_null(13)) t.last_ns = topics.column_int(13);
    if (const auto* type = find_type(t.info.type_name)) t.info.idl_file = type->idl_file;
    topics_.push_back(std::move(t));
  }
}

const StoredTopic* LogFile::find_topic(std::string_view name) const {
  for (const auto& t : topics_) {
    if (t.info.name == name) return &t;
  }
  return nullptr;
}

const TypeInfo* LogFile::find_type(std::string_view name) const {
  for (const auto& t : types_) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

void LogFile::for_each_sample(const std::vector<std::int64_t>& topic_ids,
                              const std::function<bool(const StoredSample&)>& f) {
  std::string sql =
      "SELECT s.id, s.topic_id, s.log_time_ns, s.source_time_ns, w.guid, s.sequence_number, s.data "
      "FROM samples s JOIN writers w ON w.id = s.writer_id";
  if (!topic_ids.empty()) {
    sql += " WHERE s.topic_id IN (";
    for (std::size_t i = 0; i < topic_ids.size(); ++i) sql += (i ? "," : "") + std::to_string(topic_ids[i]);
    sql += ")";
  }
  // Insertion order: delivery order per writer, and log time order.
  sql += " ORDER BY s.id";
  Statement q(db_, sql);
  while (q.step()) {
    StoredSample s;
    s.id = q.column_int(0);
    s.topic_id = q.column_int(1);
    s.log_time_ns = q.column_int(2);
    s.source_time_ns = q.column_int(3);
    std::size_t n = 0;
    const auto* guid = q.column_blob_data(4, n);
    if (guid != nullptr) std::memcpy(s.writer_guid.data(), guid, std::min(n, s.writer_guid.size()));
    s.sequence_number = static_cast<std::uint64_t>(q.column_int(5));
    s.data = q.column_blob_data(6, s.size);
    if (!f(s)) break;
  }
}

std::map<std::int64_t, std::uint64_t> LogFile::count_rows() {
  std::map<std::int64_t, std::uint64_t> out;
  Statement q(db_, "SELECT topic_id, count(*) FROM samples GROUP BY topic_id");
  while (q.step()) out[q.column_int(0)] = static_cast<std::uint64_t>(q.column_int(1));
  return out;
}

}  // namespace fzm::logger
