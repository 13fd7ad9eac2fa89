// The SQLite store without DDS: batching, counts, losses, splitting, reading back.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "fzm/logger/select.hpp"
#include "fzm/logger/store.hpp"

namespace {

using namespace fzm::logger;
namespace fs = std::filesystem;

class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fzm-store-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<TopicInfo> topics() const {
    TopicInfo a;
    a.name = "t/a";
    a.type_name = "m::A";
    a.idl_file = "m";
    a.qos = "reliable, volatile, keep-last 1";
    TopicInfo b = a;
    b.name = "t/b";
    b.transient_local = true;
    b.depth = 4;
    b.deadline_ms = 250;
    return {a, b};
  }
  std::vector<TypeInfo> types() const { return {{"m::A", "m", "module m { struct A { long x; }; };"}}; }

  static Sample sample(std::uint32_t topic, std::uint64_t seq, std::uint8_t writer) {
    Sample s;
    s.topic = topic;
    s.log_time_ns = 1000 + static_cast<std::int64_t>(seq);
    s.source_time_ns = 500 + static_cast<std::int64_t>(seq);
    s.writer_guid[0] = writer;
    s.sequence_number = seq;
    s.data = {0, 1, 0, 0, static_cast<std::uint8_t>(seq), writer};
    return s;
  }

  fs::path dir_;
};

TEST_F(StoreTest, StoresEverySampleWithItsMetadataCountsAndCatalogue) {
  const auto path = (dir_ / "rec.db").string();
  StoreOptions options;
  options.path = path;
  options.label = "unit run";
  options.batch_max_samples = 7;  // many small batches
  {
    StoreWriter writer(options, topics(), types());
    for (std::uint64_t i = 1; i <= 100; ++i)
      writer.push(sample(static_cast<std::uint32_t>(i % 2), i, i % 3 == 0 ? 9 : 8));
    writer.note_lost(1, 3);
    writer.close();
    const auto stats = writer.stats();
    EXPECT_EQ(stats.committed, 100U);
    EXPECT_EQ(stats.topics[0].samples, 50U);
    EXPECT_EQ(stats.topics[1].lost, 3U);
    EXPECT_GE(stats.batches, 100U / 7);
  }
  LogFile log(path);
  EXPECT_EQ(log.meta().at("label"), "unit run");
  EXPECT_EQ(log.meta().at("schema_version"), std::to_string(kSchemaVersion));
  EXPECT_TRUE(log.meta().count("ended_ns"));
  ASSERT_EQ(log.topics().size(), 2U);
  EXPECT_EQ(log.topics()[0].samples, 50U);
  EXPECT_EQ(log.topics()[1].samples, 50U);
  EXPECT_EQ(log.topics()[1].lost, 3U);
  EXPECT_EQ(log.topics()[1].info.depth, 4);
  EXPECT_EQ(log.topics()[1].info.deadline_ms, 250);
  EXPECT_TRUE(log.topics()[1].info.transient_local);
  EXPECT_EQ(*log.topics()[0].first_ns, 1002);
  EXPECT_EQ(*log.topics()[0].last_ns, 1100);
  ASSERT_NE(log.find_type("m::A"), nullptr);
  EXPECT_NE(log.find_type("m::A")->idl_text.find("struct A"), std::string::npos);

  std::uint64_t expected = 1;
  log.for_each_sample({}, [&](const StoredSample& s) {
    EXPECT_EQ(s.sequence_number, expected);
    EXPECT_EQ(s.topic_id, static_cast<std::int64_t>(expected % 2) + 1);
    EXPECT_EQ(s.source_time_ns, 500 + static_cast<std::int64_t>(expected));
    EXPECT_EQ(s.writer_guid[0], expected % 3 == 0 ? 9 : 8);
    EXPECT_EQ(s.size, 6U);
    EXPECT_EQ(s.data[4], static_cast<std::uint8_t>(expected));
    ++expected;
    return true;
  });
  EXPECT_EQ(expected, 101U);
  std::uint64_t only_b = 0;
  log.for_each_sample({2}, [&](const StoredSample& s) {
    EXPECT_EQ(s.topic_id, 2);
    ++only_b;
    return true;
  });
  EXPECT_EQ(only_b, 50U);
}

// A batch that never fills is still committed once it is old enough, while
// the writer is open (what bounds the loss after a SIGKILL).
TEST_F(StoreTest, CommitsAPartialBatchOnceItIsOldEnough) {
  StoreOptions options;
  options.path = (dir_ / "partial.db").string();
  options.batch_max_samples = 1000;
  options.batch_max_age = std::chrono::milliseconds(20);
  StoreWriter writer(options, topics(), types());
  for (std::uint64_t i = 1; i <= 5; ++i) writer.push(sample(0, i, 1));
  std::vector<Sample> more;
  for (std::uint64_t i = 6; i <= 8; ++i) more.push_back(sample(1, i, 1));
  writer.push(std::move(more));
  std::uint64_t committed = 0;
  for (int i = 0; i < 500 && committed < 8; ++i) {  // generous: up to 5 s on a loaded machine
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    committed = writer.stats().committed;
  }
  EXPECT_EQ(committed, 8U);
  LogFile log(options.path);  // another connection sees them before close
  EXPECT_EQ(log.topics()[0].samples, 5U);
  EXPECT_EQ(log.topics()[1].samples, 3U);
  writer.close();
}

TEST_F(StoreTest, SplitsBySizeIntoNumberedPartsWithoutLosingAny) {
  StoreOptions options;
  options.path = (dir_ / "run.db").string();
  options.batch_max_samples = 10;
  options.split_bytes = 2000;
  std::vector<std::string> files;
  {
    StoreWriter writer(options, topics(), types());
    for (std::uint64_t i = 1; i <= 500; ++i) {
      auto s = sample(0, i, 1);
      s.data.resize(100, 0xab);
      writer.push(std::move(s));
    }
    writer.close();
    files = writer.stats().files;
  }
  ASSERT_GT(files.size(), 3U);
  EXPECT_EQ(files[0], part_path(options.path, 0));
  EXPECT_EQ(fs::path(files[1]).filename(), "run_001.db");
  std::uint64_t next = 1;
  for (const auto& f : files) {
    LogFile log(f);
    EXPECT_EQ(log.meta().at("part"), std::to_string(&f - files.data()));
    std::uint64_t in_file = 0;
    log.for_each_sample({}, [&](const StoredSample& s) {
      EXPECT_EQ(s.sequence_number, next++);
      ++in_file;
      return true;
    });
    EXPECT_EQ(log.topics()[0].samples, in_file);
  }
  EXPECT_EQ(next, 501U);
}

TEST_F(StoreTest, RefusesToOverwriteAndNamesTheFile) {
  const auto path = (dir_ / "exists.db").string();
  std::ofstream(path) << "x";
  StoreOptions options;
  options.path = path;
  try {
    StoreWriter writer(options, topics(), types());
    FAIL() << "overwrote";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  try {
    LogFile log(path);
    FAIL() << "opened a non-recording";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  EXPECT_THROW(LogFile((dir_ / "missing.db").string()), StoreError);
}

TEST_F(StoreTest, ARestartedLoggerKeepsTheFileBeforeItAndRecordsIntoTheNextFreeName) {
  const auto path = (dir_ / "run.db").string();
  std::ofstream(path) << "a killed logger's file";
  std::ofstream(dir_ / "run.1.db") << "and an earlier restart's";
  EXPECT_EQ(next_free_path(path), (dir_ / "run.2.db").string());
  StoreOptions options;
  options.path = path;
  options.next_if_exists = true;
  {
    StoreWriter writer(options, topics(), types());
    writer.push(sample(0, 1, 1));
    writer.close();
    ASSERT_EQ(writer.stats().files, std::vector<std::string>{(dir_ / "run.2.db").string()});
  }
  LogFile log((dir_ / "run.2.db").string());
  EXPECT_EQ(log.meta().at("follows"), path);
  EXPECT_EQ(log.find_topic("t/a")->samples, 1U);
  std::ifstream kept(path);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(kept), {}), "a killed logger's file");
}

TEST(LoggerSelect, IncludeAndExcludePatterns) {
  EXPECT_TRUE(topic_selected("fzm/mobile/scan", {}, {}));
  EXPECT_TRUE(topic_selected("fzm/mobile/scan", {"fzm/mobile/*"}, {}));
  EXPECT_FALSE(topic_selected("fzm/arm/state", {"fzm/mobile/*"}, {}));
  EXPECT_FALSE(topic_selected("fzm/mobile/scan", {"fzm/*"}, {"*/scan"}));
  EXPECT_TRUE(topic_selected("fzm/mobile/state", {"fzm/*"}, {"*/scan"}));
}

TEST(LoggerSelect, AwaitedWritersAreParsedAndCheckedAgainstTheRecordedTopics) {
  const std::vector<std::string> recorded{"fzm/mobile/state", "fzm/mobile/drive_cmd", "fzm/nav/local_goal"};
  const auto a = parse_awaited_writers(
      {"fzm/mobile/state=1", "fzm/nav/local_goal=2", "fzm/mobile/drive_cmd", "fzm/nav/local_goal=1"},
      recorded);
  ASSERT_EQ(a.size(), 3U);
  EXPECT_EQ(a[0].topic, "fzm/mobile/state");
  EXPECT_EQ(a[0].count, 1U);
  EXPECT_EQ(a[1].topic, "fzm/nav/local_goal");
  EXPECT_EQ(a[1].count, 2U);  // the larger of the two
  EXPECT_EQ(a[2].count, 1U);  // no count: one writer
  EXPECT_EQ(still_awaited(a, recorded, {1, 1, 2}), "");
  EXPECT_EQ(still_awaited(a, recorded, {1, 0, 1}),
            "fzm/nav/local_goal (matched 1 of 2), fzm/mobile/drive_cmd (matched 0 of 1)");
  EXPECT_EQ(still_awaited(a, recorded, {}), still_awaited(a, recorded, {0, 0, 0}));
  for (const std::string bad : {"fzm/mobile/state=0", "fzm/mobile/state=x",
                                "fzm/mobile/state=", "fzm/arm/state=1", "fzm/mobile/state=2x"}) {
    try {
      parse_awaited_writers({bad}, recorded);
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--await-writers '" + bad + "'"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
