// fzm-foxglove with real processes and Foxglove's own client: a Node
// program (check_bridge.mjs: @foxglove/ws-protocol, omgidl-serialization,
// @foxglove/schemas) connects during an `fzm run` of a lockstep scenario,
// subscribes to every channel and decodes every sample; then the run's
// recording is replayed with `fzm replay` and shows the same way.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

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

// Starts fzm-foxglove on a free port of 127.0.0.1; returns the port.
int start_bridge(fzm::testing::ProcessGroup& procs, const fs::path& dir) {
  const auto port_file = dir / "port";
  procs.start("bridge",
              command_for("fzm-foxglove", {"--port", "0", "--port-file", port_file.string(), "--scenario",
                                           kScenario.string(), "--log-level", "warn"}));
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

// Waits for the client to end by itself; its report goes to the test's output.
void expect_client_passes(fzm::process::Child& client) {
  const auto status = client.wait_for(170s);
  std::vector<std::string> report;
  fzm::testing::wait_for_line(client, "\x01 never", 2s, &report);
  std::string text;
  for (const auto& l : report) text += l + "\n";
  ASSERT_TRUE(status.has_value()) << "the client did not end\n" << text;
  EXPECT_TRUE(status->success()) << status->describe() << "\n" << text;
  std::cout << text;
}

TEST(FoxgloveBridge, OfficialClientDecodesEverySampleOfALockstepRun) {
  fzm::testing::DomainLease domain;
  const auto dir = scratch("live");
  const auto db = dir / "run.db";
  fzm::testing::ProcessGroup procs(domain.id());
  const int port = start_bridge(procs, dir);
  ASSERT_GT(port, 0);
  auto& client = start_client(procs, port);
  auto& run = procs.start(
      "run",
      command_for("fzm", {"run", kScenario.string(), "--domain", std::to_string(domain.id()), "--record",
                          db.string(), "--timeout", "120", "--logs", (dir / "logs").string()}));
  const auto ran = run.wait_for(150s);
  ASSERT_TRUE(ran.has_value());
  ASSERT_TRUE(ran->success()) << ran->describe();
  expect_client_passes(client);

  // The recording, replayed: the same topics and the same scene.
  auto& again = start_client(procs, port);
  auto& replay =
      procs.start("replay", command_for("fzm", {"replay", db.string(), "--rate", "4", "--wait-for-readers",
                                                "1", "--log-level", "warn"}));
  const auto replayed = replay.wait_for(150s);
  ASSERT_TRUE(replayed.has_value());
  ASSERT_TRUE(replayed->success()) << replayed->describe();
  expect_client_passes(again);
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
