// A logger SIGKILLed mid-mission under `fzm launch` (issue 15's fault
// tests): the launcher restarts it, the mission arrives without a collision
// as if nothing had happened (the logger is no lockstep participant and
// nobody waits for it once running), the killed logger's file is kept whole
// and the restarted one records the rest into the next file. Real time,
// real processes, real DDS; label `faults`.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "fzm/logger/store.hpp"
#include "fzm/testing/harness.hpp"

namespace fzm::logger {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using fzm::testing::command_for;
using fzm::testing::wait_until;

// Live processes whose command line holds `needle` (not zombies).
std::set<pid_t> processes_with(const std::string& needle) {
  std::set<pid_t> out;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || !std::isdigit(static_cast<unsigned char>(name[0]))) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string content((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    const auto close = content.rfind(')');
    if (close == std::string::npos || content.substr(close + 2, 1) == "Z") continue;
    std::ifstream in(entry.path() / "cmdline");
    std::string cmd((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (auto& c : cmd)
      if (c == '\0') c = ' ';
    if (cmd.find(needle) != std::string::npos) out.insert(static_cast<pid_t>(std::stol(name)));
  }
  return out;
}

std::uint64_t committed_states(const std::string& db) {
  if (!fs::exists(db)) return 0;
  try {
    LogFile peek(db);
    const auto* t = peek.find_topic("fzm/mobile/state");
    return t ? t->samples : 0;
  } catch (const StoreError&) {
    return 0;
  }
}

TEST(LoggerFault, ASigkilledLoggerIsRestartedTheMissionArrivesAndBothFilesHoldTheirShare) {
  fzm::testing::DomainLease domain;
  const fs::path dir = fs::temp_directory_path() / ("fzm-logger-fault-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string db = (dir / "run.db").string();
  const std::string source = FZM_SOURCE_DIR;
  // Real time at twice the wall clock: exp2 is 586 steps (29 s simulated).
  std::ofstream(dir / "deploy.yaml")
      << "name: logger-fault\nstop_grace_s: 3\nprocesses:\n"
      << "  - name: planner\n    command: fzm-planner\n    args: [--map, " << source
      << "/scenarios/office/map.yaml, --exit-on-clock-end, --log-level, warn]\n"
      << "    required: false\n"
      << "  - name: navigator\n    command: fzm-navigator\n"
      << "    args: [--exit-on-clock-end, --escape, \"off\", --log-level, warn]\n"
      << "    required: false\n"
      << "  - name: logger\n    command: fzm-logger\n    args: [-o, " << db
      << ", --if-exists, next, --log-level, warn]\n    required: false\n"
      << "    restart: {policy: on-failure, limit: 2, backoff_s: 0.2}\n"
      << "  - name: sim\n    command: fzm-sim\n    args: [--scenario, " << source
      << "/scenarios/office/exp2.yaml, --mode, realtime, --realtime-factor, \"2\", "
      << "--min-subscribers, \"3\", --summary, " << (dir / "summary.json").string() << "]\n";
  fzm::testing::ProcessGroup procs(domain.id());
  auto& launch = procs.start("launch", command_for("fzm", {"launch", (dir / "deploy.yaml").string()}));

  // Mid-mission: once the first file holds 100 committed states (5 s of 29).
  ASSERT_TRUE(wait_until([&] { return committed_states(db) >= 100; }, 90s, 50ms))
      << "the logger never recorded";
  const auto loggers = processes_with("fzm-logger -o " + db);
  ASSERT_EQ(loggers.size(), 1U);
  const pid_t killed = *loggers.begin();
  ASSERT_EQ(::kill(killed, SIGKILL), 0);

  const auto status = launch.wait_for(180s);
  ASSERT_TRUE(status.has_value()) << "fzm launch did not end";
  EXPECT_EQ(status->code, 0) << "the scenario's goals were not met";

  // The mission as fzm-sim saw it: arrived, no collision.
  std::ifstream summary_in(dir / "summary.json");
  const std::string summary((std::istreambuf_iterator<char>(summary_in)), std::istreambuf_iterator<char>());
  EXPECT_NE(summary.find("\"goals_met\":true"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"collisions\":0"), std::string::npos) << summary;

  // The killed logger's file: whole (integrity), never closed.
  {
    Database check(db, Database::Mode::kReadWrite);
    Statement integrity(check, "PRAGMA integrity_check");
    ASSERT_TRUE(integrity.step());
    EXPECT_EQ(integrity.column_text(0), "ok");
  }
  LogFile first(db);
  EXPECT_EQ(first.meta().count("ended_ns"), 0U);
  const auto* first_states = first.find_topic("fzm/mobile/state");
  ASSERT_NE(first_states, nullptr);
  EXPECT_GE(first_states->samples, 100U);

  // The restarted logger's file: follows the first, closed cleanly, and
  // records states from after the kill.
  const std::string second_path = (dir / "run.1.db").string();
  ASSERT_TRUE(fs::exists(second_path)) << "the restarted logger recorded nowhere";
  LogFile second(second_path);
  EXPECT_EQ(second.meta().at("follows"), db);
  EXPECT_EQ(second.meta().count("ended_ns"), 1U);
  const auto* second_states = second.find_topic("fzm/mobile/state");
  ASSERT_NE(second_states, nullptr);
  EXPECT_GT(second_states->samples, 0U);
  ASSERT_TRUE(first_states->last_ns && second_states->first_ns);
  EXPECT_LT(*first_states->last_ns, *second_states->first_ns);

  // Nothing left: every process of the deployment has ended.
  EXPECT_TRUE(wait_until([&] { return processes_with(dir.string()).empty(); }, 10s, 100ms));
  procs.stop_all();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fzm::logger
