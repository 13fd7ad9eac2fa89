// Reading a recording back: its catalogue and its samples in insertion order.
#include "fzm/logger/store.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>

namespace fzm::logger {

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
