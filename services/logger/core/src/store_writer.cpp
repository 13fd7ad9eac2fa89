// The recording's writer thread: a bounded queue filled by push(), drained in
// batched transactions, the loss totals, and the split into parts.
#include "fzm/logger/store.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

namespace fzm::logger {

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string part_path(const std::string& base, int index) {
  std::filesystem::path p(base);
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, "_%03d", index);
  const auto name = p.stem().string() + suffix + p.extension().string();
  return (p.parent_path() / name).string();
}

std::string next_free_path(const std::string& path) {
  const std::filesystem::path p(path);
  for (int n = 1;; ++n) {
    const auto candidate =
        (p.parent_path() / (p.stem().string() + "." + std::to_string(n) + p.extension().string()));
    if (!std::filesystem::exists(candidate)) return candidate.string();
  }
}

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
  if (!options_.progress_file.empty()) progress_ = std::make_unique<ProgressFile>(options_.progress_file);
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
  auto path = splitting ? part_path(options_.path, part_) : options_.path;
  std::string follows;
  if (std::filesystem::exists(path)) {
    if (!options_.next_if_exists)
      throw StoreError(path +
                       ": already exists (refusing to overwrite a recording; --if-exists next keeps it)");
    follows = path;
    path = next_free_path(path);
  }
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
  if (!follows.empty()) meta.emplace("follows", follows);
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
  if (progress_) progress_->add_taken(1);  // taken from DDS: from here a crash is the logger's loss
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
  if (progress_) progress_->add_taken(samples.size());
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
    if (progress_) progress_->set_committed(stats_.committed);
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

}  // namespace fzm::logger
