// The progress file: counts a reader can take from a live or a dead logger.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "fzm/logger/progress.hpp"
#include "fzm/logger/store.hpp"

namespace fzm::logger {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / ("fzm-progress-" + std::to_string(::getpid()) + "-" + name);
}

TEST(ProgressFile, CountsAreReadableWhileTheWriterLivesAndAfterItIsGone) {
  const auto path = scratch("live").string();
  {
    ProgressFile f(path);
    auto p = read_progress(path);
    ASSERT_TRUE(p.has_value());
    EXPECT_EQ(p->taken, 0U);
    EXPECT_EQ(p->committed, 0U);
    EXPECT_EQ(p->pid, ::getpid());
    f.add_taken(7);
    f.add_taken(5);
    f.set_committed(10);
    p = read_progress(path);
    EXPECT_EQ(p->taken, 12U);
    EXPECT_EQ(p->committed, 10U);
  }
  // Unmapped (as after the process died): the file keeps the last counts.
  const auto p = read_progress(path);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->taken, 12U);
  EXPECT_EQ(p->committed, 10U);
  fs::remove(path);
}

TEST(ProgressFile, AnythingElseIsNotAProgressFile) {
  EXPECT_FALSE(read_progress(scratch("missing").string()).has_value());
  const auto shorter = scratch("short");
  std::ofstream(shorter) << "FZMLOGP1";  // the magic, but not a page: must not fault
  EXPECT_FALSE(read_progress(shorter.string()).has_value());
  const auto other = scratch("other");
  std::ofstream(other) << std::string(4096, 'x');
  EXPECT_FALSE(read_progress(other.string()).has_value());
  fs::remove(shorter);
  fs::remove(other);
  EXPECT_THROW(ProgressFile("/nonexistent-dir/p"), StoreError);
}

TEST(ProgressFile, TheStoreCountsWhatItIsHandedAndWhatItCommits) {
  const auto db = scratch("store.db").string();
  const auto path = scratch("store").string();
  fs::remove(db);
  TopicInfo t;
  t.name = "fzm/bench/ping";
  t.type_name = "fzm::msg::PingSample";
  t.idl_file = "system";
  {
    StoreOptions o;
    o.path = db;
    o.progress_file = path;
    StoreWriter w(o, {t}, {{t.type_name, "system", "module fzm { module msg { }; };"}});
    for (std::uint64_t i = 1; i <= 25; ++i) {
      Sample s;
      s.topic = 0;
      s.sequence_number = i;
      s.data = {1, 2, 3};
      w.push(std::move(s));
    }
    EXPECT_EQ(read_progress(path)->taken, 25U);
    w.close();
    EXPECT_EQ(read_progress(path)->committed, 25U);
  }
  fs::remove(db);
  fs::remove(path);
}

}  // namespace
}  // namespace fzm::logger
