// fzm-logger as a process, over real DDS: several publisher processes at a
// high rate, every sample in the database once and in order per writer;
// SIGKILL mid-run leaves a database holding every committed batch whole; and
// its contract, clause by clause (LoggerContract).
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <mutex>
#include <optional>

#include <gtest/gtest.h>

#include "fzm/dds/participant.hpp"
#include "fzm/logger/cdr.hpp"
#include "fzm/logger/contracts.hpp"
#include "fzm/logger/progress.hpp"
#include "fzm/logger/store.hpp"
#include "fzm/testing/conform.hpp"
#include "fzm/testing/harness.hpp"

namespace {

using namespace std::chrono_literals;
using namespace fzm::logger;
namespace fs = std::filesystem;
using fzm::testing::command_for;

fs::path scratch(const std::string& name) {
  auto dir = fs::temp_directory_path() / ("fzm-logger-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

struct WriterRows {
  std::string topic;
  std::vector<std::uint64_t> sequence;  // in insertion order
  std::vector<std::uint64_t> payload_seq;
};

// Every row, grouped by writer, checking each payload decodes.
std::map<Guid, WriterRows> rows_by_writer(LogFile& log) {
  std::map<std::int64_t, const StoredTopic*> by_id;
  for (const auto& t : log.topics()) by_id[t.id] = &t;
  std::map<Guid, WriterRows> out;
  log.for_each_sample({}, [&](const StoredSample& s) {
    const auto* topic = by_id.at(s.topic_id);
    auto& w = out[s.writer_guid];
    w.topic = topic->info.name;
    w.sequence.push_back(s.sequence_number);
    const auto decoded = decode_cdr(contract_registry(), topic->info.type_name, s.data, s.size);
    EXPECT_TRUE(decoded) << decoded.error;
    if (decoded) {
      const auto* seq = decoded.value->field(topic->info.type_name == "fzm::msg::RangeScan" ? "step" : "seq");
      w.payload_seq.push_back(seq != nullptr ? seq->u : 0);
    }
    return true;
  });
  return out;
}

bool consecutive_from_one(const std::vector<std::uint64_t>& v) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] != i + 1) return false;
  }
  return true;
}

TEST(LoggerRecord, EverySampleFromSeveralProcessesIsStoredOnceInOrder) {
  fzm::testing::DomainLease domain;
  const auto dir = scratch("all");
  const auto db = (dir / "rec.db").string();
  constexpr int kPing = 30000;
  constexpr int kScan = 8000;
  fzm::testing::ProcessGroup procs(domain.id());
  auto& logger = procs.start(
      "logger", command_for("fzm-logger", {"-o", db, "--label", "loss test", "--include", "fzm/bench/*",
                                           "--include", "fzm/mobile/scan", "--log-level", "warn"}));
  std::vector<fzm::process::Child*> pubs;
  for (int i = 0; i < 2; ++i) {
    pubs.push_back(&procs.start("ping" + std::to_string(i),
                                command_for("fzm-logger-pub", {"--count", std::to_string(kPing), "--wait",
                                                               "40", "--log-level", "warn"})));
  }
  for (const char* id : {"r1", "r2"}) {
    pubs.push_back(&procs.start(
        std::string("scan-") + id,
        command_for("fzm-logger-pub", {"--topic", "scan", "--id", id, "--count", std::to_string(kScan),
                                       "--payload", "16", "--wait", "40", "--log-level", "warn"})));
  }
  for (auto* p : pubs) {
    const auto status = p->wait_for(90s);
    ASSERT_TRUE(status.has_value()) << "publisher did not finish";
    ASSERT_TRUE(status->success()) << status->describe();
  }
  // The logger's status topic reports the committed counts per topic.
  {
    fzm::dds::Participant participant({.domain_id = domain.id(), .name = "status-check"});
    std::mutex mutex;
    fzm::msg::LoggerStatus last;
    fzm::dds::Reader<fzm::msg::LoggerStatus> status_reader(
        participant, fzm::dds::topics::kLoggerStatus,
        [&](const fzm::msg::LoggerStatus& s, const fzm::dds::SampleMeta&) {
          std::lock_guard lock(mutex);
          last = s;
        });
    const auto ping_count = [&]() -> std::uint64_t {
      std::lock_guard lock(mutex);
      for (const auto& t : last.topics()) {
        if (t.topic() == "fzm/bench/ping") return t.samples();
      }
      return 0;
    };
    EXPECT_TRUE(fzm::testing::wait_until([&] { return ping_count() == 2U * kPing; }, 20s))
        << "status reports " << ping_count() << " ping samples";
    std::lock_guard lock(mutex);
    EXPECT_EQ(last.lost(), 0U);
    EXPECT_EQ(last.file(), db);
  }
  const auto status = logger.terminate(10s);
  ASSERT_TRUE(status.success()) << status.describe();

  LogFile log(db);
  EXPECT_EQ(log.meta().at("label"), "loss test");
  ASSERT_NE(log.find_topic("fzm/bench/ping"), nullptr);
  ASSERT_EQ(log.find_topic("fzm/sim/clock"), nullptr) << "--include ignored";
  EXPECT_EQ(log.find_topic("fzm/bench/ping")->samples, 2U * kPing);
  EXPECT_EQ(log.find_topic("fzm/mobile/scan")->samples, 2U * kScan);
  for (const auto& t : log.topics()) EXPECT_EQ(t.lost, 0U) << t.info.name;
  const auto rows = log.count_rows();
  EXPECT_EQ(rows.at(log.find_topic("fzm/bench/ping")->id), 2U * kPing);

  const auto writers = rows_by_writer(log);
  ASSERT_EQ(writers.size(), 4U);
  for (const auto& [guid, w] : writers) {
    SCOPED_TRACE(w.topic);
    const std::size_t expected = w.topic == "fzm/bench/ping" ? kPing : kScan;
    EXPECT_EQ(w.sequence.size(), expected);
    EXPECT_TRUE(consecutive_from_one(w.sequence)) << "RTPS sequence numbers not 1..N in insertion order";
    EXPECT_TRUE(consecutive_from_one(w.payload_seq)) << "payload counters not 1..N";
  }
  fs::remove_all(dir);
}

// A fleet of more than 10 robots (Fast DDS's default of 10 instances per
// endpoint refused the 11th robot on; the logger's readers are keep-all):
// 24 robots' scans from a keep-all writer and 24 more from a keep-last one
// writing in rounds, as the services do (each round acknowledged before the
// next). Every robot and every sample is stored, in order per writer.
TEST(LoggerRecord, TwentyFourRobotsPerWriterEveryKeyAndSampleStored) {
  fzm::testing::DomainLease domain;
  const auto dir = scratch("keys");
  const auto db = (dir / "keys.db").string();
  constexpr int kRobots = 24;
  constexpr int kAllRounds = 150;  // keep-all writer: samples per robot
  constexpr int kLastRounds = 40;  // keep-last writer: samples per robot
  fzm::testing::ProcessGroup procs(domain.id());
  auto& logger = procs.start(
      "logger", command_for("fzm-logger", {"-o", db, "--include", "fzm/mobile/scan", "--log-level", "warn"}));
  const auto robots = std::to_string(kRobots);
  auto& all = procs.start(
      "scan-all", command_for("fzm-logger-pub", {"--topic", "scan", "--id", "a", "--keys", robots, "--count",
                                                 std::to_string(kRobots * kAllRounds), "--payload", "16",
                                                 "--wait", "30", "--log-level", "warn"}));
  auto& last = procs.start(
      "scan-last", command_for("fzm-logger-pub", {"--topic", "scan", "--id", "b", "--keys", robots, "--depth",
                                                  "1", "--count", std::to_string(kRobots * kLastRounds),
                                                  "--payload", "16", "--wait", "30", "--log-level", "warn"}));
  for (auto* p : {&all, &last}) {
    const auto status = p->wait_for(60s);
    ASSERT_TRUE(status.has_value()) << "publisher did not finish";
    ASSERT_TRUE(status->success()) << status->describe();
  }
  const auto status = logger.terminate(10s);
  ASSERT_TRUE(status.success()) << status.describe();

  LogFile log(db);
  const auto* scan = log.find_topic("fzm/mobile/scan");
  ASSERT_NE(scan, nullptr);
  EXPECT_EQ(scan->samples, std::uint64_t{kRobots} * (kAllRounds + kLastRounds));
  EXPECT_EQ(scan->lost, 0U);
  std::map<std::string, int> per_robot;
  log.for_each_sample({scan->id}, [&](const StoredSample& s) {
    const auto decoded = decode_cdr(contract_registry(), scan->info.type_name, s.data, s.size);
    EXPECT_TRUE(decoded) << decoded.error;
    if (decoded && decoded.value->field("robot_id") != nullptr)
      ++per_robot[decoded.value->field("robot_id")->s];
    return true;
  });
  EXPECT_EQ(per_robot.size(), 2U * kRobots);
  for (int k = 1; k <= kRobots; ++k) {
    EXPECT_EQ(per_robot["a" + std::to_string(k)], kAllRounds) << "robot a" << k;
    EXPECT_EQ(per_robot["b" + std::to_string(k)], kLastRounds) << "robot b" << k;
  }
  const auto writers = rows_by_writer(log);
  ASSERT_EQ(writers.size(), 2U);
  for (const auto& [guid, w] : writers) {
    EXPECT_TRUE(consecutive_from_one(w.sequence)) << "RTPS sequence numbers not 1..N in insertion order";
    EXPECT_TRUE(consecutive_from_one(w.payload_seq)) << "steps not 1..N";
  }
  fs::remove_all(dir);
}

// More robots than the logger's readers keep keys for (256): Fast DDS
// acknowledges the extra robots' samples to their writer and drops them.
// They are counted as lost, never lost silently.
TEST(LoggerRecord, SamplesOfRobotsBeyondTheKeyLimitAreCountedLost) {
  fzm::testing::DomainLease domain;
  const auto dir = scratch("key-limit");
  const auto db = (dir / "keys.db").string();
  constexpr int kRobots = 256 + 8;  // fzm::dds::kKeepAllMaxInstances + 8
  constexpr int kRounds = 2;
  fzm::testing::ProcessGroup procs(domain.id());
  auto& logger = procs.start("logger", command_for("fzm-logger", {"-o", db, "--include", "fzm/mobile/scan",
                                                                  "--await-writers", "fzm/mobile/scan=1",
                                                                  "--log-level", "warn"}));
  auto& pub = procs.start(
      "scan", command_for("fzm-logger-pub", {"--topic", "scan", "--id", "r", "--keys", std::to_string(kRobots),
                                             "--depth", "1", "--count", std::to_string(kRobots * kRounds),
                                             "--payload", "16", "--wait", "30", "--log-level", "warn"}));
  const auto published = pub.wait_for(60s);
  ASSERT_TRUE(published.has_value()) << "publisher did not finish";
  ASSERT_TRUE(published->success()) << published->describe();
  const auto status = logger.terminate(10s);
  ASSERT_TRUE(status.success()) << status.describe();

  LogFile log(db);
  const auto* scan = log.find_topic("fzm/mobile/scan");
  ASSERT_NE(scan, nullptr);
  EXPECT_EQ(scan->samples, std::uint64_t{256} * kRounds);
  EXPECT_EQ(scan->lost, std::uint64_t{8} * kRounds);
  fs::remove_all(dir);
}

TEST(LoggerRecord, SigkillLeavesEveryCommittedBatchWhole) {
  fzm::testing::DomainLease domain;
  const auto dir = scratch("kill");
  const auto db = (dir / "killed.db").string();
  const auto progress = (dir / "killed.progress").string();
  fzm::testing::ProcessGroup procs(domain.id());
  auto& logger =
      procs.start("logger", command_for("fzm-logger", {"-o", db, "--include", "fzm/bench/ping", "--batch-ms",
                                                       "20", "--batch-samples", "10000", "--progress-file",
                                                       progress, "--log-level", "warn"}));
  procs.start("ping", command_for("fzm-logger-pub", {"--count", "1000000", "--rate", "20000", "--wait", "30",
                                                     "--log-level", "warn"}));
  // Wait until a good number of batches are committed, as seen by another
  // connection, then kill the logger mid-stream.
  std::uint64_t seen = 0;
  ASSERT_TRUE(fzm::testing::wait_until(
      [&] {
        if (!fs::exists(db)) return false;
        try {
          LogFile peek(db);
          seen = peek.find_topic("fzm/bench/ping")->samples;
        } catch (const StoreError&) {
          return false;
        }
        return seen >= 20000;
      },
      60s, 50ms));
  logger.signal_group(SIGKILL);
  const auto status = logger.wait_for(10s);
  ASSERT_TRUE(status.has_value());
  ASSERT_TRUE(status->signaled);
  EXPECT_EQ(status->code, SIGKILL);

  {
    Database check(db, Database::Mode::kReadWrite);
    Statement integrity(check, "PRAGMA integrity_check");
    ASSERT_TRUE(integrity.step());
    EXPECT_EQ(integrity.column_text(0), "ok");
  }
  LogFile log(db);
  EXPECT_EQ(log.meta().count("ended_ns"), 0U) << "a killed logger cannot have closed the file";
  const auto* ping = log.find_topic("fzm/bench/ping");
  ASSERT_NE(ping, nullptr);
  EXPECT_GE(ping->samples, seen);
  // The per-topic count is updated in the same transaction as the rows.
  EXPECT_EQ(log.count_rows().at(ping->id), ping->samples);
  const auto writers = rows_by_writer(log);
  ASSERT_EQ(writers.size(), 1U);
  const auto& w = writers.begin()->second;
  EXPECT_EQ(w.sequence.size(), ping->samples);
  EXPECT_TRUE(consecutive_from_one(w.sequence)) << "a gap: a committed batch is not whole";
  EXPECT_TRUE(consecutive_from_one(w.payload_seq));
  // The progress file splits what the kill cost: of the samples the logger
  // had taken from DDS, at most queue + one batch (2 x --batch-samples) were
  // not committed; the file's committed count trails the database's by at
  // most the batch committed just before the kill.
  const auto p = read_progress(progress);
  ASSERT_TRUE(p.has_value()) << "no progress file after the kill";
  EXPECT_EQ(p->pid, logger.pid());
  EXPECT_LE(p->committed, ping->samples);
  EXPECT_GE(p->committed + 10000, ping->samples);
  EXPECT_LE(ping->samples, p->taken);
  EXPECT_LE(p->taken - ping->samples, 20000U) << "the logger lost more than its bound";
  procs.stop_all();
  fs::remove_all(dir);
}

// The logger's contract (docs/logger.md, "Contract"): each clause of the
// conformance kit (common/conform, the same clauses `fzm conform logger`
// runs) is one test; FZM_LOGGER_BIN runs them against a replacement.
class LoggerContract : public fzm::testing::ClauseTest {};

TEST_P(LoggerContract, Holds) {
  expect_clause_holds("logger", "fzm-logger");
}

INSTANTIATE_TEST_SUITE_P(Clauses, LoggerContract, ::testing::ValuesIn(fzm::testing::clause_ids("logger")),
                         fzm::testing::clause_test_name);

}  // namespace
