// The recording's schema (docs/logger.md) and the catalogue a new file
// starts with. LogFile (log_file.cpp) reads the same tables back.
#include "fzm/logger/store.hpp"

namespace fzm::logger {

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

}  // namespace fzm::logger
