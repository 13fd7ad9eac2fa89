// The Cyclone DDS navigator (examples/cyclone_navigator) against the
// project's own processes: `fzm run` of a Robuter scenario with it in place
// of fzm-navigator (FZM_NAVIGATOR_BIN): the goal met, no collision, one
// state hash; and its peer-loss report and exit when fzm-sim dies. Each
// leases its own DDS domain (fzm run does; the harness here).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <atomic>
#include <csignal>
#include <mutex>

#include "fzm/dds/participant.hpp"
#include "fzm/dds/topics.hpp"
#include "fzm/process/child.hpp"
#include "fzm/sim/summary.hpp"
#include "fzm/testing/harness.hpp"

namespace {

namespace fs = std::filesystem;

struct RunResult {
  int code = -1;
  std::string json;  // the last line that is a JSON object
  std::string all;   // everything it printed
};

// `fzm run scenarios/robuter/local_a.yaml --json ARGS...` with the example
// in place of fzm-navigator.
RunResult fzm_run(const std::vector<std::string>& args) {
  const fs::path bin = fs::path(FZM_BINARY_DIR) / "bin";
  const auto out_file =
      fs::temp_directory_path() / ("fzm-cyclone-run-" + std::to_string(::getpid()) + ".out");
  fzm::process::Spec spec;
  spec.argv = {(bin / "fzm").string(),
               "run",
               (fs::path(FZM_SOURCE_DIR) / "scenarios/robuter/local_a.yaml").string(),
               "--json",
               "--timeout",
               "40"};
  spec.argv.insert(spec.argv.end(), args.begin(), args.end());
  // An absolute path without spaces: the variable is split on spaces.
  spec.env["FZM_NAVIGATOR_BIN"] = (bin / "cyclone-navigator").string();
  spec.output = fzm::process::Output::kFile;
  spec.output_file = out_file.string();
  auto child = fzm::process::Child::spawn(spec);
  const auto status = child.wait_for(std::chrono::seconds(50));
  RunResult run;
  if (status) run.code = status->signaled ? 128 + status->code : status->code;
  std::ifstream in(out_file);
  for (std::string line; std::getline(in, line);) {
    run.all += line + "\n";
    if (!line.empty() && line.front() == '{') run.json = line;
  }
  fs::remove(out_file);
  return run;
}

TEST(CycloneNavigator, RunsARobuterScenarioToItsGoal) {
  const RunResult run = fzm_run({});
  EXPECT_EQ(run.code, 0) << run.all;
  const std::string& json = run.json;
  ASSERT_FALSE(json.empty()) << run.all;
  const auto summary = fzm::sim::summary_from_json(json);
  EXPECT_EQ(summary.end, fzm::sim::EndReason::kGoalsMet) << json;
  EXPECT_TRUE(summary.goals_met) << json;
  EXPECT_EQ(summary.collisions, 0u) << json;
  EXPECT_EQ(summary.refused_commands, 0u) << json;
  EXPECT_EQ(summary.lockstep_timeouts, 0u) << json;
  std::printf("cyclone-navigator local_a: %llu steps, %.2f s simulated, %.2f s wall, path %.2f m\n",
              static_cast<unsigned long long>(summary.steps), summary.sim_time_s, summary.wall_time_s,
              summary.robots.empty() ? 0.0 : summary.robots.front().path_length_m);
}

}  // namespace

namespace {

// Its answers depend only on what the lockstep manifest covers, so three
// runs give one state hash (docs/sim.md, "Determinism").
TEST(CycloneNavigator, RunsAreReproducible) {
  const RunResult run = fzm_run({"--repeat", "3"});
  EXPECT_EQ(run.code, 0) << run.all;
  const auto at = run.json.find("\"distinct_hashes\":[");
  ASSERT_NE(at, std::string::npos) << run.all;
  const std::string hashes = run.json.substr(at, run.json.find(']', at) - at);
  std::size_t n = 0;
  for (auto p = hashes.find("\"state_hash\""); p != std::string::npos;
       p = hashes.find("\"state_hash\"", p + 1))
    ++n;
  EXPECT_EQ(n, 1u) << hashes;
  EXPECT_NE(hashes.find("\"runs\":3"), std::string::npos) << hashes;
}

}  // namespace

namespace {

// Peer loss (docs/navigator.md): fzm-sim SIGKILLed while the robot drives in
// real time: SAFETY_PEER_SILENT from "fzm-navigator" for robot/r1 with the
// reason, on the Fast DDS side, then exit status 3 under --exit-on-clock-end.
TEST(CycloneNavigator, ReportsASilentSimulatorAndExits) {
  using namespace std::chrono_literals;
  namespace msg = fzm::msg;
  const fs::path bin = fs::path(FZM_BINARY_DIR) / "bin";
  fzm::testing::DomainLease domain;
  fzm::testing::ProcessGroup procs(domain.id());
  fzm::dds::Participant participant({.domain_id = domain.id(), .name = "cyclone-peer-test"});
  std::mutex m;
  std::vector<msg::SafetyEvent> events;
  fzm::dds::Reader<msg::SafetyEvent> safety(participant, fzm::dds::topics::kSafetyEvent,
                                            [&](const msg::SafetyEvent& e, const fzm::dds::SampleMeta&) {
                                              std::lock_guard lock(m);
                                              events.push_back(e);
                                            });
  std::atomic<int> commands{0};
  fzm::dds::Reader<msg::DriveCommand> drive(
      participant, fzm::dds::topics::kDriveCommand,
      [&](const msg::DriveCommand&, const fzm::dds::SampleMeta&) { ++commands; });
  auto& nav = procs.start("navigator", {(bin / "cyclone-navigator").string(), "--exit-on-clock-end"});
  auto& sim = procs.start("sim", {(bin / "fzm-sim").string(), "--scenario",
                                  (fs::path(FZM_SOURCE_DIR) / "scenarios/robuter/local_a.yaml").string(),
                                  "--mode", "realtime", "--log-level", "warn"});
  ASSERT_TRUE(fzm::testing::wait_until([&] { return commands.load() >= 10; }, 30s))
      << "the navigator never drove";
  sim.signal_group(SIGKILL);
  const auto killed = std::chrono::steady_clock::now();
  const auto silent = [&]() -> std::optional<msg::SafetyEvent> {
    std::lock_guard lock(m);
    for (const auto& e : events)
      if (e.kind() == msg::SAFETY_PEER_SILENT && e.source() == "fzm-navigator" && e.subject() == "robot/r1")
        return e;
    return std::nullopt;
  };
  ASSERT_TRUE(fzm::testing::wait_until([&] { return silent().has_value(); }, 10s)) << "no SAFETY_PEER_SILENT";
  const double reported = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  EXPECT_GE(silent()->since_s(), 1.5);
  EXPECT_NE(std::string(silent()->reason()).find("fzm-sim silent"), std::string::npos) << silent()->reason();
  const auto status = nav.wait_for(15s);
  ASSERT_TRUE(status.has_value()) << "the navigator did not exit";
  EXPECT_EQ(status->shell_code(), 3) << status->describe();
  const double ended = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  std::printf("cyclone-navigator peer loss: reported %.2f s, exited %.2f s after fzm-sim's SIGKILL\n",
              reported, ended);
}

}  // namespace
