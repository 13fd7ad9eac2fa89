// `fzm replay`, `fzm echo` and `fzm topics` as processes over real DDS.
#include <unistd.h>

#include <filesystem>
#include <regex>

#include <gtest/gtest.h>

#include "fzm/logger/store.hpp"
#include "fzm/testing/harness.hpp"

namespace {

using namespace std::chrono_literals;
using namespace fzm::logger;
namespace fs = std::filesystem;
using fzm::testing::command_for;

fs::path scratch(const std::string& name) {
  auto dir = fs::temp_directory_path() / ("fzm-replay-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

struct Recorded {
  std::vector<std::vector<std::uint8_t>> payloads;
  std::int64_t first = 0, last = 0;
};

Recorded samples_of(const std::string& db, const std::string& topic) {
  LogFile log(db);
  Recorded r;
  const auto* t = log.find_topic(topic);
  if (t == nullptr || t->samples == 0) return r;
  log.for_each_sample({t->id}, [&](const StoredSample& s) {
    r.payloads.emplace_back(s.data, s.data + s.size);
    if (r.first == 0) r.first = s.log_time_ns;
    r.last = s.log_time_ns;
    return true;
  });
  return r;
}

void record(fzm::testing::ProcessGroup& procs, const std::string& name, const std::string& db) {
  procs.start(name, command_for("fzm-logger", {"-o", db, "--include", "fzm/mobile/scan", "--include",
                                               "fzm/bench/ping", "--log-level", "warn"}));
}

TEST(LoggerReplay, RepublishesTheFilteredTopicsBytesWithScaledTiming) {
  fzm::testing::DomainLease domain;
  const auto dir = scratch("timing");
  const auto original = (dir / "original.db").string();
  const auto replayed = (dir / "replayed.db").string();
  {
    fzm::testing::ProcessGroup procs(domain.id());
    record(procs, "logger", original);
    auto& scan =
        procs.start("scan", command_for("fzm-logger-pub", {"--topic", "scan", "--id", "rp", "--count", "150",
                                                           "--rate", "100", "--log-level", "warn"}));
    auto& ping =
        procs.start("ping", command_for("fzm-logger-pub", {"--count", "100", "--log-level", "warn"}));
    ASSERT_TRUE(scan.wait_for(60s).value_or(fzm::process::ExitStatus{true, 9}).success());
    ASSERT_TRUE(ping.wait_for(60s).value_or(fzm::process::ExitStatus{true, 9}).success());
    ASSERT_TRUE(procs.get("logger").terminate(10s).success());
  }
  const auto before = samples_of(original, "fzm/mobile/scan");
  ASSERT_EQ(before.payloads.size(), 150U);
  ASSERT_EQ(samples_of(original, "fzm/bench/ping").payloads.size(), 100U);
  {
    fzm::testing::ProcessGroup procs(domain.id());
    record(procs, "logger", replayed);
    auto& replay = procs.start(
        "replay", command_for("fzm", {"replay", original, "--rate", "2", "--include", "fzm/mobile/*",
                                      "--start-delay", "1.5", "--log-level", "warn"}));
    const auto status = replay.wait_for(60s);
    ASSERT_TRUE(status.has_value());
    ASSERT_TRUE(status->success()) << status->describe();
    ASSERT_TRUE(procs.get("logger").terminate(10s).success());
  }
  const auto after = samples_of(replayed, "fzm/mobile/scan");
  EXPECT_EQ(after.payloads, before.payloads) << "replayed bytes differ from the recorded ones";
  EXPECT_TRUE(samples_of(replayed, "fzm/bench/ping").payloads.empty()) << "--include ignored";
  // Rate 2: the span halves. A loaded machine can only stretch it.
  const double span_before = static_cast<double>(before.last - before.first);
  const double span_after = static_cast<double>(after.last - after.first);
  EXPECT_GT(span_after, 0.45 * span_before);
  EXPECT_LT(span_after, 1.0 * span_before);
  fs::remove_all(dir);
}

TEST(LoggerLive, EchoDecodesAndTopicsListsAPublisher) {
  fzm::testing::DomainLease domain;
  fzm::testing::ProcessGroup procs(domain.id());
  procs.start("scan",
              command_for("fzm-logger-pub", {"--topic", "scan", "--id", "live7", "--count", "3000", "--rate",
                                             "100", "--readers", "0", "--log-level", "warn"}));
  auto& echo = procs.start(
      "echo",
      command_for("fzm", {"echo", "fzm/mobile/scan", "-n", "3", "--timeout", "30", "--log-level", "warn"}),
      {}, fzm::process::Output::kPipe);
  std::vector<std::string> lines;
  EXPECT_TRUE(fzm::testing::wait_for_line(echo, "robot_id: \"live7\"", 30s, &lines));
  const auto status = echo.wait_for(30s);
  ASSERT_TRUE(status.has_value());
  EXPECT_TRUE(status->success()) << status->describe();

  auto& topics = procs.start("topics", command_for("fzm", {"topics", "--window", "2", "--log-level", "warn"}),
                             {}, fzm::process::Output::kPipe);
  std::vector<std::string> table;
  fzm::testing::wait_for_line(topics, "never printed", 20s, &table);
  const std::regex row(R"(fzm/mobile/scan\s+fzm::msg::RangeScan\s+1\s+\d+\s+([0-9.]+))");
  bool found = false;
  for (const auto& l : table) {
    std::smatch m;
    if (std::regex_search(l, m, row)) {
      found = true;
      EXPECT_GT(std::stod(m[1]), 0.0) << l;
    }
  }
  EXPECT_TRUE(found) << "no row for fzm/mobile/scan";
}

}  // namespace
