// The supervisor's policy, driven by a fake clock and a fake process factory:
// no process is started, no time passes.
#include <gtest/gtest.h>

#include <signal.h>

#include <set>
#include <stdexcept>

#include "fzm/launcher/status_table.hpp"
#include "fzm/launcher/supervisor.hpp"

namespace fzm::launcher {
namespace {

using std::chrono::milliseconds;
using namespace std::chrono_literals;

// Records what the supervisor asks for; pids count up from 100.
class FakeControl : public ProcessControl {
 public:
  struct Signal {
    std::size_t index;
    int sig;
    bool operator==(const Signal&) const = default;
  };
  pid_t start(std::size_t index, const ProcessSpec& spec) override {
    if (failing.contains(spec.name)) throw std::runtime_error("no such file");
    starts.push_back(index);
    return next_pid++;
  }
  void signal(std::size_t index, int sig) override { signals.push_back({index, sig}); }

  std::vector<std::size_t> starts;
  std::vector<Signal> signals;
  std::set<std::string> failing;
  pid_t next_pid = 100;
};

ProcessSpec spec(const std::string& name, bool required = true) {
  ProcessSpec p;
  p.name = name;
  p.command = p.executable = "/bin/" + name;
  p.required = required;
  p.stop_grace = 2000ms;
  return p;
}

RestartPolicy on_failure(int limit, milliseconds backoff, double factor = 2.0, milliseconds max = 10000ms) {
  RestartPolicy r;
  r.kind = RestartKind::kOnFailure;
  r.limit = limit;
  r.backoff = backoff;
  r.backoff_factor = factor;
  r.backoff_max = max;
  return r;
}

process::ExitStatus exited(int code) {
  return {false, code};
}
process::ExitStatus killed(int sig) {
  return {true, sig};
}

class SupervisorTest : public ::testing::Test {
 protected:
  Supervisor& make(std::vector<ProcessSpec> processes) {
    Deployment d;
    d.file = "test.yaml";
    d.name = "test";
    d.processes = std::move(processes);
    sup_ = std::make_unique<Supervisor>(std::move(d), control_,
                                        [this](std::string_view l) { log_.emplace_back(l); });
    return *sup_;
  }
  ProcState state(std::size_t i) const { return sup_->status().at(i).state; }
  pid_t pid(std::size_t i) const { return sup_->status().at(i).pid; }

  TimePoint t0_ = TimePoint{} + 1000s;
  FakeControl control_;
  std::vector<std::string> log_;
  std::unique_ptr<Supervisor> sup_;
};

TEST_F(SupervisorTest, StartsEveryProcessInFileOrder) {
  auto& s = make({spec("a"), spec("b"), spec("c")});
  s.start(t0_);
  EXPECT_EQ(control_.starts, (std::vector<std::size_t>{0, 1, 2}));
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(state(i), ProcState::kRunning);
  EXPECT_EQ(pid(1), 101);
  EXPECT_FALSE(s.finished());
  EXPECT_FALSE(s.next_deadline().has_value());
}

TEST_F(SupervisorTest, OnFailureRestartsWithGrowingBackoffThenGivesUp) {
  auto crasher = spec("crasher");
  crasher.restart = on_failure(3, 100ms, 2.0, 300ms);
  auto& s = make({crasher, spec("other")});
  s.start(t0_);
  TimePoint now = t0_;
  const milliseconds expected[] = {100ms, 200ms, 300ms};  // the third is capped
  for (int k = 0; k < 3; ++k) {
    s.on_exit(0, exited(1), now);
    EXPECT_EQ(state(0), ProcState::kPending);
    ASSERT_TRUE(s.next_deadline().has_value());
    EXPECT_EQ(*s.next_deadline(), now + expected[k]);
    s.tick(now + expected[k] - 1ms);
    EXPECT_EQ(control_.starts.size(), static_cast<std::size_t>(2 + k)) << "restarted before its back-off";
    now += expected[k];
    s.tick(now);
    EXPECT_EQ(control_.starts.size(), static_cast<std::size_t>(3 + k));
    EXPECT_EQ(state(0), ProcState::kRunning);
    EXPECT_EQ(s.status()[0].restarts, k + 1);
  }
  // The fourth failure is past the limit: it is required, so everything stops.
  s.on_exit(0, killed(SIGSEGV), now);
  EXPECT_EQ(state(0), ProcState::kFailed);
  EXPECT_TRUE(s.stopping());
  EXPECT_EQ(control_.signals, (std::vector<FakeControl::Signal>{{1, SIGTERM}}));
  s.on_exit(1, killed(SIGTERM), now + 10ms);
  EXPECT_TRUE(s.finished());
  EXPECT_EQ(s.exit_code(), kExitRequiredFailed);
}

TEST_F(SupervisorTest, LimitZeroMeansNoRestart) {
  auto p = spec("p");
  p.restart = on_failure(0, 100ms);
  auto& s = make({p});
  s.start(t0_);
  s.on_exit(0, exited(2), t0_);
  EXPECT_EQ(state(0), ProcState::kFailed);
  EXPECT_TRUE(s.finished());
  EXPECT_EQ(s.exit_code(), kExitRequiredFailed);
  EXPECT_EQ(control_.starts.size(), 1u);
}

TEST_F(SupervisorTest, SuccessfulExitIsNotRestartedEvenOnFailurePolicy) {
  auto p = spec("p", false);
  p.restart = on_failure(3, 100ms);
  auto& s = make({p, spec("keeper", false)});
  s.start(t0_);
  s.on_exit(0, exited(0), t0_);
  EXPECT_EQ(state(0), ProcState::kExited);
  s.tick(t0_ + 1s);
  EXPECT_EQ(control_.starts.size(), 2u);
  EXPECT_FALSE(s.finished());  // the other one still runs
  s.on_exit(1, exited(0), t0_ + 2s);
  EXPECT_TRUE(s.finished());
  EXPECT_EQ(s.exit_code(), kExitOk);
  EXPECT_TRUE(control_.signals.empty());
}

TEST_F(SupervisorTest, OptionalFailureLeavesOthersRunningAndSetsExitCode3) {
  auto& s = make({spec("main"), spec("extra", false)});
  s.start(t0_);
  s.on_exit(1, exited(4), t0_);
  EXPECT_EQ(state(1), ProcState::kFailed);
  EXPECT_EQ(state(0), ProcState::kRunning);
  EXPECT_FALSE(s.stopping());
  s.request_stop(t0_ + 1s, "SIGINT");
  s.on_exit(0, exited(0), t0_ + 1100ms);
  EXPECT_TRUE(s.finished());
  EXPECT_EQ(s.exit_code(), kExitOptionalFailed);
}

TEST_F(SupervisorTest, RequiredProcessExitingStopsAllWithCodeZero) {
  auto& s = make({spec("scenario"), spec("nav", false)});
  s.start(t0_);
  s.on_exit(0, exited(0), t0_);
  EXPECT_TRUE(s.stopping());
  EXPECT_EQ(control_.signals, (std::vector<FakeControl::Signal>{{1, SIGTERM}}));
  s.on_exit(1, exited(0), t0_ + 5ms);
  EXPECT_EQ(state(1), ProcState::kStopped);
  EXPECT_TRUE(s.finished());
  EXPECT_EQ(s.exit_code(), kExitOk);
}

TEST_F(SupervisorTest, StopSendsTermThenKillAfterGrace) {
  auto slow = spec("slow");
  slow.stop_grace = 500ms;
  auto& s = make({spec("quick"), slow});
  s.start(t0_);
  s.request_stop(t0_, "SIGTERM");
  EXPECT_EQ(control_.signals, (std::vector<FakeControl::Signal>{{0, SIGTERM}, {1, SIGTERM}}));
  EXPECT_EQ(state(0), ProcState::kStopping);
  s.on_exit(0, killed(SIGTERM), t0_ + 10ms);
  EXPECT_EQ(state(0), ProcState::kStopped);
  ASSERT_TRUE(s.next_deadline().has_value());
  EXPECT_EQ(*s.next_deadline(), t0_ + 500ms);
  s.tick(t0_ + 499ms);
  EXPECT_EQ(control_.signals.size(), 2u);
  s.tick(t0_ + 500ms);
  EXPECT_EQ(control_.signals.back(), (FakeControl::Signal{1, SIGKILL}));
  s.tick(t0_ + 900ms);
  EXPECT_EQ(control_.signals.size(), 3u) << "SIGKILL is sent once";
  EXPECT_FALSE(s.finished());
  s.on_exit(1, killed(SIGKILL), t0_ + 510ms);
  EXPECT_TRUE(s.finished());
  EXPECT_EQ(s.exit_code(), kExitOk);
}

TEST_F(SupervisorTest, SecondStopRequestKillsAtOnce) {
  auto& s = make({spec("a"), spec("b")});
  s.start(t0_);
  s.request_stop(t0_, "SIGINT");
  s.on_exit(0, exited(0), t0_ + 1ms);
  s.request_stop(t0_ + 2ms, "SIGINT");
  EXPECT_EQ(control_.signals, (std::vector<FakeControl::Signal>{{0, SIGTERM}, {1, SIGTERM}, {1, SIGKILL}}));
}

TEST_F(SupervisorTest, StopCancelsPendingRestart) {
  auto p = spec("p");
  p.restart = on_failure(5, 1s);
  auto& s = make({p});
  s.start(t0_);
  s.on_exit(0, exited(1), t0_);
  EXPECT_EQ(state(0), ProcState::kPending);
  s.request_stop(t0_ + 10ms, "SIGTERM");
  EXPECT_TRUE(s.finished());
  s.tick(t0_ + 5s);
  EXPECT_EQ(control_.starts.size(), 1u);
  EXPECT_TRUE(control_.signals.empty()) << "nothing was running to signal";
}

TEST_F(SupervisorTest, FailedStartCountsAsAFailure) {
  auto p = spec("p", false);
  p.restart = on_failure(1, 50ms);
  auto& s = make({p, spec("q")});
  control_.failing.insert("p");
  s.start(t0_);
  EXPECT_EQ(state(0), ProcState::kPending);
  EXPECT_EQ(state(1), ProcState::kRunning);
  EXPECT_NE(s.status()[0].last_failure.find("could not start"), std::string::npos);
  s.tick(t0_ + 50ms);
  EXPECT_EQ(state(0), ProcState::kFailed);
  EXPECT_EQ(s.exit_code(), kExitOptionalFailed);
  EXPECT_FALSE(s.stopping());
}

// `fzm run`'s deployments: any process that cannot be started stops the
// run, required or not, and nothing after it starts.
TEST_F(SupervisorTest, StartFailureStopsAllWhenTheDeploymentSaysSo) {
  Deployment d;
  d.name = "run";
  d.processes = {spec("logger", false), spec("nav", false), spec("sim")};
  d.start_failure_stops = true;
  control_.failing.insert("nav");
  Supervisor s(d, control_);
  s.start(t0_);
  EXPECT_EQ(control_.starts, (std::vector<std::size_t>{0}));
  EXPECT_TRUE(s.stopping());
  EXPECT_EQ(s.exit_code(), kExitRequiredFailed);
  EXPECT_EQ(s.status()[1].state, ProcState::kFailed);
  EXPECT_EQ(s.status()[2].state, ProcState::kStopped);
  EXPECT_EQ(control_.signals, (std::vector<FakeControl::Signal>{{0, SIGTERM}}));
}

TEST_F(SupervisorTest, ExitWhileStoppingOthersIsAStopNotAFailure) {
  auto p = spec("p");
  p.restart = on_failure(5, 10ms);
  auto& s = make({spec("boss"), p});
  s.start(t0_);
  s.on_exit(0, exited(0), t0_);  // required: stops p
  s.on_exit(1, exited(1), t0_ + 1ms);
  EXPECT_EQ(state(1), ProcState::kStopped);
  EXPECT_TRUE(s.finished());
  EXPECT_EQ(s.exit_code(), kExitOk);
  EXPECT_EQ(control_.starts.size(), 2u);
}

TEST_F(SupervisorTest, HeartbeatsAreMatchedByPid) {
  auto& s = make({spec("a"), spec("b")});
  s.start(t0_);
  HeartbeatSample hb;
  hb.name = "fzm-sim";
  hb.pid = 101;
  hb.state = "running";
  hb.version = "0.1.0";
  s.on_heartbeat(hb, t0_ + 1s);
  hb.pid = 999;  // not ours
  s.on_heartbeat(hb, t0_ + 1s);
  const auto st = s.status();
  EXPECT_FALSE(st[0].heartbeat.has_value());
  ASSERT_TRUE(st[1].heartbeat.has_value());
  EXPECT_EQ(st[1].heartbeat->sample.name, "fzm-sim");
  EXPECT_FALSE(st[1].heartbeat->lost);
  s.on_heartbeat_lost(101, t0_ + 2s);
  EXPECT_TRUE(s.status()[1].heartbeat->lost);
  s.on_heartbeat(hb, t0_ + 2s);  // pid 999: still not ours
  hb.pid = 100;
  s.on_heartbeat(hb, t0_ + 3s);
  EXPECT_FALSE(s.status()[0].heartbeat->lost);
  s.on_exit(0, killed(SIGKILL), t0_ + 4s);
  EXPECT_TRUE(s.status()[0].heartbeat->lost) << "a dead process's last heartbeat is not shown as alive";
}

TEST_F(SupervisorTest, HeartbeatTimeoutStopsAndRestartsAHungService) {
  auto p = spec("p");
  p.heartbeat_timeout = 2s;
  p.stop_grace = 1s;
  p.restart = on_failure(1, 100ms);
  auto& s = make({p});
  s.start(t0_);
  EXPECT_EQ(*s.next_deadline(), t0_ + 2s);  // the first heartbeat is due by then
  HeartbeatSample hb;
  hb.pid = 100;
  hb.state = "running";
  s.on_heartbeat(hb, t0_ + 1500ms);
  s.tick(t0_ + 3s);
  EXPECT_EQ(state(0), ProcState::kRunning) << "a heartbeat came 1.5 s ago";
  s.tick(t0_ + 3500ms);
  EXPECT_EQ(state(0), ProcState::kStopping);
  EXPECT_EQ(control_.signals, (std::vector<FakeControl::Signal>{{0, SIGTERM}}));
  s.on_exit(0, killed(SIGTERM), t0_ + 3600ms);
  EXPECT_EQ(state(0), ProcState::kPending) << "a hung service is a failure: restarted per policy";
  EXPECT_NE(s.status()[0].last_failure.find("no heartbeat"), std::string::npos);
  s.tick(t0_ + 3700ms);
  EXPECT_EQ(state(0), ProcState::kRunning);
  EXPECT_FALSE(s.status()[0].heartbeat.has_value()) << "the new instance starts without a heartbeat";
}

TEST(StatusTable, AlignsColumnsAndShowsRestartsAndHeartbeat) {
  const TimePoint now = TimePoint{} + 100s;
  ProcessStatus a;
  a.name = "sim";
  a.pid = 4242;
  a.state = ProcState::kRunning;
  a.restarts = 2;
  a.heartbeat = HeartbeatSeen{{"fzm-sim", 4242, "0.1.0", "running", "", 7}, now - 300ms, false};
  ProcessStatus b;
  b.name = "nav";
  b.required = false;
  b.state = ProcState::kPending;
  b.last_failure = "exited with code 1";
  b.next_start = now + 2s;
  const std::string table = launch_status_table({a, b}, now);
  EXPECT_EQ(table,
            "NAME            PID   STATE    RESTARTS  HEARTBEAT  VERSION  AGE   LAST\n"
            "sim             4242  running  2         running    0.1.0    0.3s  -\n"
            "nav (optional)  -     pending  0         -          -        -     exited with code 1 (restart "
            "in 2.0s)\n");
}

TEST(StatusTable, HeartbeatTableSortsByNameAndMarksLost) {
  const TimePoint now = TimePoint{} + 100s;
  std::vector<HeartbeatSeen> seen{{{"fzm-sim", 20, "0.1.0", "running", "", 1}, now - 75s, true},
                                  {{"fzm-arm", 10, "0.1.0", "ready", "lockstep", 1}, now - 12s, false}};
  EXPECT_EQ(heartbeat_table(seen, now),
            "NAME     PID  STATE  VERSION  AGE    DETAIL\n"
            "fzm-arm  10   ready  0.1.0    12s    lockstep\n"
            "fzm-sim  20   lost   0.1.0    1m15s\n");
}

}  // namespace
}  // namespace fzm::launcher
