// fzm-foxglove with real processes and Foxglove's own client: a Node
// program (check_bridge.mjs: @foxglove/ws-protocol, omgidl-serialization,
// @foxglove/schemas) connects during an `fzm run` of a lockstep scenario,
// subscribes to every channel and decodes every sample; then the run's
// recording is replayed with `fzm replay` and shows the same way. And the
// bridge's page in Chromium, driven by puppeteer-core (check_page.mjs).
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>

#include <gtest/gtest.h>

#include "fzm/logger/store.hpp"
#include "fzm/testing/harness.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using fzm::testing::command_for;

const fs::path kScenario = fs::path(FZM_SOURCE_DIR) / "scenarios" / "robuter" / "local_a.yaml";
const fs::path kCheck = fs::path(FZM_FOXGLOVE_CHECK_DIR) / "check_bridge.mjs";

fs::path scratch(const std::string& name) {
  auto dir = fs::temp_directory_path() / ("fzm-foxglove-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The bridge's name on fzm/logger/status, which fzm-sim awaits (fzm run --await).
constexpr const char* kBridgeName = "test-bridge";

// Starts fzm-foxglove on a free port of 127.0.0.1; returns the port. It
// reports ready once one client is subscribed to every channel and its
// readers have matched what a robuter run writes per step (fzm-sim's and
// fzm-navigator's writers) and heard the heartbeats of the bridge, fzm-sim,
// fzm-navigator and fzm-logger: the counts fzm run gives its own logger.
int start_bridge(fzm::testing::ProcessGroup& procs, const fs::path& dir, int heartbeats = 4) {
  const auto port_file = dir / "port";
  procs.start("bridge", command_for("fzm-foxglove", {"--port",
                                                     "0",
                                                     "--port-file",
                                                     port_file.string(),
                                                     "--scenario",
                                                     kScenario.string(),
                                                     "--name",
                                                     kBridgeName,
                                                     "--ready-when-clients",
                                                     "1",
                                                     "--await-writers",
                                                     "fzm/sim/clock=1",
                                                     "--await-writers",
                                                     "fzm/mobile/state=1",
                                                     "--await-writers",
                                                     "fzm/mobile/scan=1",
                                                     "--await-writers",
                                                     "fzm/mobile/drive_cmd=1",
                                                     "--await-writers",
                                                     "fzm/nav/status=1",
                                                     "--await-heartbeats",
                                                     std::to_string(heartbeats),
                                                     "--log-level",
                                                     "warn"}));
  EXPECT_TRUE(fzm::testing::wait_until([&] { return fs::exists(port_file); }, 20s));
  int port = 0;
  std::ifstream(port_file) >> port;
  return port;
}

// Starts the Node client; returns once it has subscribed to every channel.
fzm::process::Child& start_client(fzm::testing::ProcessGroup& procs, int port) {
  auto& client = procs.start(
      "client",
      {FZM_NODE, kCheck.string(), "--url", "ws://127.0.0.1:" + std::to_string(port), "--until-clock-end",
       "--timeout", "150",
       // What a robuter run writes (fzm-sim and fzm-navigator)...
       "--expect", "fzm/sim/clock", "--expect", "fzm/sim/world", "--expect", "fzm/sim/robot_description",
       "--expect", "fzm/mobile/state", "--expect", "fzm/mobile/scan", "--expect", "fzm/mobile/drive_cmd",
       "--expect", "fzm/nav/local_goal", "--expect", "fzm/nav/status", "--expect", "fzm/system/heartbeat",
       "--expect", "foxglove/scene", "--expect", "foxglove/scan",
       // ...and the scene it makes of it.
       "--entity", "walls", "--entity", "obstacles", "--entity", "robot/r1", "--entity", "goal/r1"},
      {}, fzm::process::Output::kPipe);
  std::vector<std::string> seen;
  EXPECT_TRUE(fzm::testing::wait_for_line(client, "subscribed", 30s, &seen));
  return client;
}

// Waits for the client to end by itself; its report goes to the test's
// output and is returned.
std::string expect_client_passes(fzm::process::Child& client) {
  const auto status = client.wait_for(170s);
  std::vector<std::string> report;
  fzm::testing::wait_for_line(client, "\x01 never", 2s, &report);
  std::string text;
  for (const auto& l : report) text += l + "\n";
  EXPECT_TRUE(status.has_value()) << "the client did not end\n" << text;
  if (status) {
    EXPECT_TRUE(status->success()) << status->describe() << "\n" << text;
  }
  std::cout << text;
  return text;
}

// The samples a client's report counts on `topic` (-1: not in the report).
long decoded(const std::string& report, const std::string& topic) {
  std::smatch m;
  if (!std::regex_search(report, m, std::regex("\"" + topic + "\": (\\d+)"))) return -1;
  return std::stol(m[1].str());
}

// The steps of `topic`'s samples the client saw: first, last, distinct.
struct Steps {
  long first = -1, last = -1, distinct = -1;
};
Steps steps(const std::string& report, const std::string& topic) {
  std::smatch m;
  if (!std::regex_search(
          report, m,
          std::regex("\"" + topic +
                     "\": \\{\\s*\"first\": (\\d+),\\s*\"last\": (\\d+),\\s*\"distinct\": (\\d+)")))
    return {};
  return {std::stol(m[1].str()), std::stol(m[2].str()), std::stol(m[3].str())};
}

// The per-step topics of the run.
const char* const kPerStep[] = {"fzm/sim/clock", "fzm/mobile/state", "fzm/mobile/scan",
                                "fzm/mobile/drive_cmd", "fzm/nav/status"};

TEST(FoxgloveBridge, OfficialClientDecodesEverySampleOfALockstepRun) {
  fzm::testing::DomainLease domain;
  const auto dir = scratch("live");
  const auto db = dir / "run.db";
  fzm::testing::ProcessGroup procs(domain.id());
  const int port = start_bridge(procs, dir);
  ASSERT_GT(port, 0);
  auto& client = start_client(procs, port);
  auto& run = procs.start(
      "run", command_for("fzm", {"run", kScenario.string(), "--domain", std::to_string(domain.id()),
                                 "--record", db.string(), "--await", kBridgeName, "--timeout", "120",
                                 "--logs", (dir / "logs").string()}));
  const auto ran = run.wait_for(150s);
  ASSERT_TRUE(ran.has_value());
  ASSERT_TRUE(ran->success()) << ran->describe();
  const auto live = expect_client_passes(client);
  // Live, the bridge sees every sample: fzm-sim waited for it (fzm run
  // --await) until the client was subscribed to every channel and the
  // bridge's readers had matched the run's writers: every step from 0 to
  // the last, once each, no gap.
  std::uint64_t recorded_steps = 0;
  {
    fzm::logger::LogFile log(db.string());
    const auto* clock = log.find_topic("fzm/sim/clock");
    ASSERT_NE(clock, nullptr);
    recorded_steps = clock->samples;
  }
  ASSERT_GT(recorded_steps, 100U);
  for (const char* topic : kPerStep) {
    const auto s = steps(live, topic);
    EXPECT_EQ(s.first, 0) << topic;
    EXPECT_EQ(s.last, static_cast<long>(recorded_steps) - 1) << topic;
    EXPECT_EQ(s.distinct, s.last - s.first + 1) << topic << ": a gap";
    EXPECT_EQ(decoded(live, topic), static_cast<long>(recorded_steps)) << topic;
  }

  // The recording, replayed: the same topics and the same scene.
  auto& again = start_client(procs, port);
  auto& replay =
      procs.start("replay", command_for("fzm", {"replay", db.string(), "--rate", "4", "--wait-for-readers",
                                                "1", "--log-level", "warn"}));
  const auto replayed = replay.wait_for(150s);
  ASSERT_TRUE(replayed.has_value());
  ASSERT_TRUE(replayed->success()) << replayed->describe();
  const auto replay_report = expect_client_passes(again);
  // Replayed, every recorded sample: the replay waited for the bridge's readers.
  for (const char* topic : kPerStep) {
    const auto s = steps(replay_report, topic);
    EXPECT_EQ(s.first, 0) << topic;
    EXPECT_EQ(s.last, static_cast<long>(recorded_steps) - 1) << topic;
    EXPECT_EQ(decoded(replay_report, topic), static_cast<long>(recorded_steps)) << topic;
  }
  fs::remove_all(dir);
}

// Debian's chromium: where CMake found it, else on the PATH; "" if none.
std::string chromium() {
  if (const fs::path configured = FZM_CHROMIUM; configured.is_absolute() && fs::exists(configured))
    return configured.string();
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "";
  for (std::size_t at = 0; at <= dirs.size();) {
    const auto end = std::min(dirs.find(':', at), dirs.size());
    for (const char* name : {"chromium", "chromium-browser"}) {
      const auto candidate = fs::path(dirs.substr(at, end - at)) / name;
      if (!candidate.parent_path().empty() && ::access(candidate.c_str(), X_OK) == 0)
        return candidate.string();
    }
    at = end + 1;
  }
  return "";
}

// The page at / in a real browser during a lockstep run that awaits the
// bridge (fzm run --await): it connects, draws the robot where fzm/mobile/state
// says it is at the step it shows, and the robot moves; a screenshot of it is
// left in the build tree (docs/foxglove.md, "The page").
TEST(FoxgloveBridge, PageInChromiumDrawsTheRobotWhereTheSimulatorSaysItIs) {
  const auto browser = chromium();
  ASSERT_FALSE(browser.empty()) << "chromium not found (FZM_CHROMIUM, PATH): the page test needs Debian's "
                                   "chromium; deploy/setup.sh installs it (apt-get install chromium)";
  fzm::testing::DomainLease domain;
  const auto dir = scratch("page");
  fzm::testing::ProcessGroup procs(domain.id());
  // fzm-sim, fzm-navigator and the bridge itself send heartbeats (no logger: no --record).
  const int port = start_bridge(procs, dir, 3);
  ASSERT_GT(port, 0);
  const fs::path png = FZM_FOXGLOVE_PAGE_PNG;
  fs::remove(png);
  auto& page =
      procs.start("page",
                  {FZM_NODE, (fs::path(FZM_FOXGLOVE_CHECK_DIR) / "check_page.mjs").string(), "--url",
                   "http://127.0.0.1:" + std::to_string(port) + "/", "--chromium", browser, "--robot", "r1",
                   "--screenshot", png.string(), "--timeout", "90", "--min-travel", "2"},
                  {}, fzm::process::Output::kPipe);
  std::vector<std::string> seen;
  const bool subscribed = fzm::testing::wait_for_line(page, "subscribed", 40s, &seen);
  if (!subscribed) {
    fzm::testing::wait_for_line(page, "\x01 never", 2s, &seen);
    std::string text;
    for (const auto& l : seen) text += l + "\n";
    FAIL() << "the page never subscribed\n" << text;
  }
  auto& run = procs.start("run", command_for("fzm", {"run", kScenario.string(), "--domain",
                                                     std::to_string(domain.id()), "--await", kBridgeName,
                                                     "--timeout", "60", "--logs", (dir / "logs").string()}));
  const auto ran = run.wait_for(90s);
  ASSERT_TRUE(ran.has_value());
  ASSERT_TRUE(ran->success()) << ran->describe();
  const auto report = expect_client_passes(page);
  // Chromium (a process group of its own, puppeteer's) is gone too.
  const long browser_pid = decoded(report, "browserPid");
  ASSERT_GT(browser_pid, 0) << report;
  EXPECT_TRUE(fzm::testing::wait_until([&] { return ::kill(static_cast<pid_t>(browser_pid), 0) != 0; }, 10s))
      << "chromium " << browser_pid << " outlived the page test";
  ASSERT_TRUE(fs::exists(png)) << png;
  EXPECT_GT(fs::file_size(png), 1000U) << png;
  std::cout << "[test] the page during the run: " << png.string() << "\n";
  fs::remove_all(dir);
}

TEST(FoxgloveBridge, AnswersHelpAndRefusesABadAddress) {
  fzm::testing::DomainLease domain;
  fzm::testing::ProcessGroup procs(domain.id());
  // The program and `fzm foxglove`, the same service.
  int n = 0;
  for (const auto& argv :
       {command_for("fzm-foxglove", {"--help"}), command_for("fzm", {"foxglove", "--help"})}) {
    auto& help = procs.start("help" + std::to_string(++n), argv, {}, fzm::process::Output::kPipe);
    std::vector<std::string> lines;
    fzm::testing::wait_for_line(help, "\x01 never", 10s, &lines);
    const auto h = help.wait_for(10s);
    ASSERT_TRUE(h.has_value());
    EXPECT_TRUE(h->success()) << h->describe();
    std::string text;
    for (const auto& l : lines) text += l + "\n";
    EXPECT_NE(text.find("--address"), std::string::npos) << text;
    EXPECT_NE(text.find("127.0.0.1"), std::string::npos) << text;
    EXPECT_NE(text.find("--scenario"), std::string::npos) << text;
  }
  auto& bad =
      procs.start("bad", command_for("fzm-foxglove", {"--address", "no-such-address", "--port", "0"}));
  const auto b = bad.wait_for(20s);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->shell_code(), 2) << b->describe();  // a configuration error
}

}  // namespace
