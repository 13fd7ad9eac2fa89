// `fzm launch` and `fzm status` as users run them: the real fzm binary
// supervising real processes over real DDS, each test on its own domain.
// Restarts and orphans are checked by the pids the supervised processes
// record and by process/group liveness, never by reading the launcher's log.
#include <gtest/gtest.h>

#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "fzm/testing/harness.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using fzm::testing::command_for;
using fzm::testing::wait_until;

// /proc/<pid>/stat's state letter and process group, if the process exists.
struct ProcStat {
  char state = '?';
  long pgrp = 0;
};
std::optional<ProcStat> proc_stat(const std::string& pid) {
  std::ifstream in("/proc/" + pid + "/stat");
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = content.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return std::nullopt;
  std::istringstream rest(content.substr(close + 2));
  ProcStat s;
  long ppid = 0;
  rest >> s.state >> ppid >> s.pgrp;
  return s;
}

// True when `pid` no longer runs: gone, or a zombie not reaped yet (here
// PID 1 reaps orphans only every second or so).
bool gone(pid_t pid) {
  const auto s = proc_stat(std::to_string(pid));
  return !s || s->state == 'Z';
}

// True when no live process is left in process group `pgid`.
bool group_gone(pid_t pgid) {
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || !std::isdigit(static_cast<unsigned char>(name[0]))) continue;
    const auto s = proc_stat(name);
    if (s && s->pgrp == pgid && s->state != 'Z') return false;
  }
  return true;
}

struct Record {
  std::vector<pid_t> starts;
  std::vector<long long> start_ms;
  std::vector<pid_t> grandchildren;
};

Record read_record(const fs::path& file) {
  Record r;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string kind;
    long long pid = 0;
    words >> kind >> pid;
    if (kind == "start") {
      long long ms = 0;
      words >> ms;
      r.starts.push_back(static_cast<pid_t>(pid));
      r.start_ms.push_back(ms);
    } else if (kind == "grandchild") {
      r.grandchildren.push_back(static_cast<pid_t>(pid));
    }
  }
  return r;
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

class LaunchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/fzm-launch-test-XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
  }
  void TearDown() override {
    children_.clear();  // terminates (SIGTERM, then SIGKILL) and reaps what still runs
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  std::string launchee() const { return fzm::testing::bin_dir() + "/fzm-test-launchee"; }
  fs::path record(const std::string& name) const { return dir_ / (name + ".record"); }

  fs::path write(const std::string& name, const std::string& yaml) {
    const fs::path file = dir_ / name;
    std::ofstream(file) << yaml;
    return file;
  }

  // Starts `fzm launch FILE`; its output (the children's too) goes to a file.
  fzm::process::Child& launch(const fs::path& file, std::vector<std::string> extra = {}) {
    auto argv = command_for("fzm", {"launch", file.string()});
    argv.insert(argv.end(), extra.begin(), extra.end());
    output_ = dir_ / "launcher.out";
    return start(argv, output_);
  }

  // Starts `argv` on the test's domain with its output appended to `output`;
  // stopped and reaped at the end of the test whatever happens.
  fzm::process::Child& start(std::vector<std::string> argv, const fs::path& output) {
    fzm::process::Spec spec;
    spec.argv = std::move(argv);
    spec.env = {{"FZM_DOMAIN", domain_.str()}};
    spec.output = fzm::process::Output::kFile;
    spec.output_file = output.string();
    children_.push_back(std::make_unique<fzm::process::Child>(fzm::process::Child::spawn(spec)));
    return *children_.back();
  }

  // Every pid the launchees recorded, and their groups, are gone.
  void expect_no_orphans(const std::vector<std::string>& names) {
    for (const auto& name : names) {
      const Record r = read_record(record(name));
      for (pid_t pid : r.starts) {
        EXPECT_TRUE(wait_until([&] { return gone(pid) && group_gone(pid); }, 5s)) << name << " pid " << pid;
      }
      for (pid_t pid : r.grandchildren) {
        EXPECT_TRUE(wait_until([&] { return gone(pid); }, 5s)) << name << " grandchild " << pid;
      }
    }
  }

  fzm::testing::DomainLease domain_;
  std::vector<std::unique_ptr<fzm::process::Child>> children_;
  fs::path dir_;
  fs::path output_;
};

TEST_F(LaunchTest, RestartsCrashingProcessWithBackoffUpToItsLimitThenStopsAll) {
  const auto file = write("crash.yaml", R"(name: crash
processes:
  - name: crasher
    command: )" + launchee() + R"(
    args: [--record, )" + record("crasher").string() +
                                            R"(, --exit-after-ms, "50", --code, "3"]
    service: false
    restart: {policy: on-failure, limit: 2, backoff_s: 0.3, backoff_factor: 2}
  - name: bystander
    command: )" + launchee() + R"(
    args: [--record, )" + record("bystander").string() +
                                            R"(, --grandchild]
    service: false
    required: false
)");
  auto& launcher = launch(file);
  const auto status = launcher.wait_for(30s);
  ASSERT_TRUE(status.has_value()) << slurp(output_);
  EXPECT_EQ(status->shell_code(), 1) << "a required process failed for good\n" << slurp(output_);

  const Record r = read_record(record("crasher"));
  ASSERT_EQ(r.starts.size(), 3u) << "one start and two restarts\n" << slurp(output_);
  // Each restart waits for its back-off after the 50 ms run: 300 ms, then 600 ms.
  EXPECT_GE(r.start_ms[1] - r.start_ms[0], 50 + 300);
  EXPECT_GE(r.start_ms[2] - r.start_ms[1], 50 + 600);
  EXPECT_EQ(read_record(record("bystander")).starts.size(), 1u);
  expect_no_orphans({"crasher", "bystander"});
}

TEST_F(LaunchTest, ProcessThatRecoversAfterRestartsKeepsRunningUntilSigterm) {
  const auto file = write("recover.yaml", R"(processes:
  - name: flaky
    command: )" + launchee() + R"(
    args: [--record, )" + record("flaky").string() +
                                              R"(, --exit-after-ms, "20", --fail-first, "2"]
    service: false
    restart: {policy: on-failure, limit: 5, backoff_s: 0.05}
)");
  auto& launcher = launch(file);
  ASSERT_TRUE(wait_until([&] { return read_record(record("flaky")).starts.size() >= 3; }, 20s))
      << slurp(output_);
  const pid_t third = read_record(record("flaky")).starts.at(2);
  // Its third run does not fail: no fourth start, and it stays up.
  ASSERT_FALSE(wait_until([&] { return read_record(record("flaky")).starts.size() > 3 || gone(third); }, 1s));
  ASSERT_TRUE(launcher.running());
  ::kill(launcher.pid(), SIGTERM);
  const auto status = launcher.wait_for(20s);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(status->shell_code(), 0) << slurp(output_);
  expect_no_orphans({"flaky"});
}

// One file, two hosts: each `fzm launch --host X` starts only its own
// processes (a's exits, b's ends with its launcher); an unknown host and a
// missing one start nothing and exit 2.
TEST_F(LaunchTest, EachHostsLauncherStartsOnlyItsOwnProcesses) {
  const auto entry = [&](const std::string& name, const std::string& host, const std::string& more) {
    return "  - name: " + name + "\n    host: " + host + "\n    command: " + launchee() +
           "\n    args: [--record, " + record(name).string() + more + "]\n    service: false\n";
  };
  const auto file = write(
      "hosts.yaml", "processes:\n" + entry("a1", "a", ", --exit-after-ms, \"100\", --code, \"0\"") +
                        entry("b1", "b", "") + entry("a2", "a", ", --exit-after-ms, \"100\", --code, \"0\""));
  // --host a: a1 and a2 run and exit 0 (required), so the launch ends with 0.
  auto& a =
      start(command_for("fzm", {"launch", "--no-heartbeats", "--host", "a", file.string()}), dir_ / "a.out");
  const auto a_status = a.wait_for(20s);
  ASSERT_TRUE(a_status.has_value()) << slurp(dir_ / "a.out");
  EXPECT_EQ(a_status->shell_code(), 0) << slurp(dir_ / "a.out");
  EXPECT_EQ(read_record(record("a1")).starts.size(), 1u);
  EXPECT_EQ(read_record(record("a2")).starts.size(), 1u);
  EXPECT_TRUE(read_record(record("b1")).starts.empty()) << "host a's launcher started host b's process";
  EXPECT_NE(slurp(dir_ / "a.out").find("2 processes on host a from"), std::string::npos)
      << slurp(dir_ / "a.out");

  // $FZM_HOST=b: b1 alone, until its launcher is stopped.
  fzm::process::Spec spec;
  spec.argv = command_for("fzm", {"launch", "--no-heartbeats", file.string()});
  spec.env = {{"FZM_DOMAIN", domain_.str()}, {"FZM_HOST", "b"}};
  spec.output = fzm::process::Output::kFile;
  spec.output_file = (dir_ / "b.out").string();
  children_.push_back(std::make_unique<fzm::process::Child>(fzm::process::Child::spawn(spec)));
  auto& b = *children_.back();
  ASSERT_TRUE(wait_until([&] { return read_record(record("b1")).starts.size() == 1; }, 10s))
      << slurp(dir_ / "b.out");
  ::kill(b.pid(), SIGTERM);
  const auto b_status = b.wait_for(20s);
  ASSERT_TRUE(b_status.has_value());
  EXPECT_EQ(b_status->shell_code(), 0) << slurp(dir_ / "b.out");
  EXPECT_EQ(read_record(record("a1")).starts.size(), 1u) << "host b's launcher started host a's process";
  expect_no_orphans({"a1", "a2", "b1"});

  // An unknown host, and no host at all: refused, nothing started.
  for (const auto& extra : std::vector<std::vector<std::string>>{{"--host", "c"}, {}}) {
    auto argv = command_for("fzm", {"launch", "--no-heartbeats"});
    argv.insert(argv.end(), extra.begin(), extra.end());
    argv.push_back(file.string());
    auto& refused = start(argv, dir_ / "refused.out");
    const auto code = refused.wait_for(20s);
    ASSERT_TRUE(code.has_value());
    EXPECT_EQ(code->shell_code(), 2) << slurp(dir_ / "refused.out");
    EXPECT_NE(slurp(dir_ / "refused.out").find(extra.empty() ? "hosts (a, b)" : "unknown host 'c'"),
              std::string::npos)
        << slurp(dir_ / "refused.out");
  }
  EXPECT_EQ(read_record(record("a1")).starts.size(), 1u);
  EXPECT_EQ(read_record(record("b1")).starts.size(), 1u);
}

TEST_F(LaunchTest, SigtermStopsEveryGroupIncludingStubbornProcessesAndGrandchildren) {
  const auto file = write("stop.yaml", R"(stop_grace_s: 0.5
processes:
  - name: polite
    command: )" + launchee() + R"(
    args: [--record, )" + record("polite").string() +
                                           R"(]
    service: false
  - name: stubborn
    command: )" + launchee() + R"(
    args: [--record, )" + record("stubborn").string() +
                                           R"(, --ignore-term]
    service: false
  - name: parent
    command: )" + launchee() + R"(
    args: [--record, )" + record("parent").string() +
                                           R"(, --grandchild]
    service: false
)");
  auto& launcher = launch(file);
  ASSERT_TRUE(wait_until(
      [&] {
        return read_record(record("polite")).starts.size() == 1 &&
               read_record(record("stubborn")).starts.size() == 1 &&
               read_record(record("parent")).grandchildren.size() == 1;
      },
      20s))
      << slurp(output_);
  const pid_t stubborn = read_record(record("stubborn")).starts[0];
  ASSERT_FALSE(gone(stubborn));
  ::kill(launcher.pid(), SIGTERM);
  const auto status = launcher.wait_for(20s);
  ASSERT_TRUE(status.has_value()) << slurp(output_);
  EXPECT_EQ(status->shell_code(), 0) << slurp(output_);
  expect_no_orphans({"polite", "stubborn", "parent"});
}

TEST_F(LaunchTest, RequiredProcessExitStopsTheOthers) {
  const auto file = write("required.yaml", R"(processes:
  - name: scenario
    command: )" + launchee() + R"(
    args: [--record, )" + record("scenario").string() +
                                               R"(, --exit-after-ms, "300", --code, "0"]
    service: false
  - name: worker
    command: )" + launchee() + R"(
    args: [--record, )" + record("worker").string() +
                                               R"(, --grandchild]
    service: false
    required: false
)");
  auto& launcher = launch(file);
  const auto status = launcher.wait_for(30s);
  ASSERT_TRUE(status.has_value()) << slurp(output_);
  EXPECT_EQ(status->shell_code(), 0) << slurp(output_);
  ASSERT_EQ(read_record(record("worker")).starts.size(), 1u);
  expect_no_orphans({"scenario", "worker"});
}

TEST_F(LaunchTest, ChildrenDieWhenTheLauncherIsKilled) {
  const auto file = write("kill.yaml", R"(processes:
  - name: a
    command: )" + launchee() + R"(
    args: [--record, )" + record("a").string() +
                                           R"(]
    service: false
  - name: b
    command: )" + launchee() + R"(
    args: [--record, )" + record("b").string() +
                                           R"(, --ignore-term]
    service: false
)");
  auto& launcher = launch(file);
  ASSERT_TRUE(wait_until(
      [&] {
        return read_record(record("a")).starts.size() == 1 && read_record(record("b")).starts.size() == 1;
      },
      20s));
  ::kill(launcher.pid(), SIGKILL);
  ASSERT_TRUE(launcher.wait_for(10s).has_value());
  expect_no_orphans({"a", "b"});
}

TEST_F(LaunchTest, BadDeploymentIsRefusedBeforeAnythingStarts) {
  const auto file = write("bad.yaml", R"(processes:
  - name: fine
    command: )" + launchee() + R"(
    args: [--record, )" + record("fine").string() +
                                          R"(]
  - name: broken
    command: )" + launchee() + R"(
    restart: {policy: sometimes}
)");
  auto& launcher = launch(file);
  const auto status = launcher.wait_for(20s);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(status->shell_code(), 2);
  EXPECT_FALSE(fs::exists(record("fine"))) << "a process was started from a refused file";
  const std::string out = slurp(output_);
  EXPECT_NE(out.find(file.string() + ":7: processes[1] (broken).restart.policy"), std::string::npos) << out;
}

TEST_F(LaunchTest, StatusTableOnSigusr1AndFzmStatusShowTheServicesHeartbeat) {
  const auto file = write("status.yaml", R"(name: status-demo
processes:
  - name: peer
    command: )" + command_for("fzm-test-peer")[0] +
                                             R"(
    args: [--mode, idle, --name, launched-peer]
)");
  auto& launcher = launch(file);
  // fzm status hears the peer (and the launcher's own heartbeat).
  const fs::path status_out = dir_ / "status.out";
  std::string table;
  ASSERT_TRUE(wait_until(
      [&] {
        std::error_code ec;
        fs::remove(status_out, ec);
        auto& s = start(command_for("fzm", {"status", "--duration", "1.5"}), status_out);
        const auto code = s.wait_for(20s);
        table = slurp(status_out);
        return code && code->shell_code() == 0 && table.find("launched-peer") != std::string::npos &&
               table.find("fzm-launch") != std::string::npos;
      },
      30s, 100ms))
      << table;
  EXPECT_NE(table.find("running"), std::string::npos) << table;
  // With --endpoints: every endpoint matches; the peer's heartbeat writer
  // matches the launcher's reader.
  fs::remove(status_out);
  auto& with_endpoints =
      start(command_for("fzm", {"status", "--endpoints", "--duration", "1.5"}), status_out);
  const auto endpoints_code = with_endpoints.wait_for(20s);
  ASSERT_TRUE(endpoints_code.has_value());
  const std::string endpoints = slurp(status_out);
  EXPECT_EQ(endpoints_code->shell_code(), 0) << endpoints;
  EXPECT_NE(endpoints.find("writer fzm/system/heartbeat [fzm::msg::Heartbeat]: matches fzm-launch (pid "),
            std::string::npos)
      << endpoints;

  // SIGUSR1: the launcher prints its table, with the peer's heartbeat state.
  ::kill(launcher.pid(), SIGUSR1);
  ASSERT_TRUE(wait_until(
      [&] {
        const std::string out = slurp(output_);
        const auto at = out.find("== fzm launch status-demo");
        if (at == std::string::npos) return false;
        std::istringstream lines(out.substr(at));
        for (std::string line; std::getline(lines, line);) {
          std::istringstream cells(line);
          std::vector<std::string> c;
          for (std::string w; cells >> w;) c.push_back(w);
          // NAME PID STATE RESTARTS HEARTBEAT ...
          if (c.size() >= 5 && c[0] == "peer") return c[2] == "running" && c[3] == "0" && c[4] == "running";
        }
        return false;
      },
      10s))
      << slurp(output_);
  ::kill(launcher.pid(), SIGINT);
  const auto status = launcher.wait_for(20s);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(status->shell_code(), 0) << slurp(output_);
}

TEST_F(LaunchTest, EndpointsThatCannotConnectAreShownWithTheReasonByTheLauncherAndFzmStatus) {
  // fzm-navigator and a peer that gets its side of three topics wrong
  // (fzm-test-peer --mode mismatched): best-effort state, a 10 ms deadline
  // on drive commands, a misspelt topic. The navigator reads its state
  // reliably, as under any profile file (on this built-in transport it
  // would read it best-effort by default, and match: docs/navigator.md).
  const auto file = write("mismatch.yaml", R"(name: mismatch
processes:
  - name: nav
    command: )" + command_for("fzm-navigator")[0] +
                                               R"(
    args: [--inputs, reliable]
  - name: bad
    command: )" + command_for("fzm-test-peer")[0] +
                                               R"(
    args: [--mode, mismatched]
)");
  auto& launcher = launch(file);
  const auto mentions_every_reason = [](const std::string& text) {
    return text.find("reader fzm/mobile/state [fzm::msg::MobileState]: matches NO writer") !=
               std::string::npos &&
           text.find("reliability: requested reliable, offered best effort") != std::string::npos &&
           text.find("deadline: requested 0.01 s, offered 2 s") != std::string::npos &&
           text.find("fzm/mobile/drive_comand is not a topic of the contract") != std::string::npos;
  };
  // The launcher says so by itself, naming its processes.
  ASSERT_TRUE(wait_until(
      [&] {
        const std::string out = slurp(output_);
        return out.find("endpoints that cannot connect") != std::string::npos &&
               out.find("nav = fzm-navigator (pid ") != std::string::npos && mentions_every_reason(out);
      },
      30s, 100ms))
      << slurp(output_);
  // fzm status --endpoints sees the same from outside, and exits 3.
  const fs::path status_out = dir_ / "status.out";
  auto& s = start(command_for("fzm", {"status", "--endpoints", "--problems", "--duration", "3"}), status_out);
  const auto code = s.wait_for(30s);
  ASSERT_TRUE(code.has_value());
  const std::string report = slurp(status_out);
  EXPECT_EQ(code->shell_code(), 3) << report;
  EXPECT_TRUE(mentions_every_reason(report)) << report;
  EXPECT_NE(report.find("fzm-navigator (pid "), std::string::npos) << report;
  // The navigator's own status callbacks name the policy in its log.
  EXPECT_NE(slurp(output_).find("incompatible QoS (RELIABILITY"), std::string::npos) << slurp(output_);
  ::kill(launcher.pid(), SIGINT);
  const auto status = launcher.wait_for(20s);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(status->shell_code(), 0) << slurp(output_);
}

TEST_F(LaunchTest, ShippedLatencyDeploymentRunsToTheEnd) {
#ifndef FZM_HAVE_LATENCY_BENCH
  GTEST_SKIP() << "fzm-bench-latency is not built (FZM_BUILD_BENCHMARKS=OFF)";
#endif
  // Short runs: the file takes its counts from the environment.
  ::setenv("FZM_LATENCY_COUNT", "200", 1);
  ::setenv("FZM_LATENCY_WARMUP", "20", 1);
  auto& launcher = launch(fs::path(FZM_SOURCE_DIR) / "deploy" / "latency.yaml");
  const auto status = launcher.wait_for(60s);
  ASSERT_TRUE(status.has_value()) << slurp(output_);
  // ping is required and exits 0 after measuring: the launch ends with 0.
  EXPECT_EQ(status->shell_code(), 0) << slurp(output_);
  const std::string out = slurp(output_);
  EXPECT_NE(out.find("[ping] | 64 B payload           |     200 |"), std::string::npos) << out;
}

}  // namespace
