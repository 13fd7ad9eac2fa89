// Fault tests of the safe stop and of peer loss (issue 15, items 2 and 4),
// over DDS in real time under `fzm launch`: fzm-sim runs
// tests/faults/data/stop_hall.yaml (a robot driving down a hall at 0.5 m/s,
// an arm sweeping on its first joint), fzm-navigator and fzm-arm drive them,
// and a process is SIGKILLed mid-run.
//
//  - the navigator: the robot drives <= 0.15 m after the kill and is at rest
//    within 0.5 s (simulated time), fzm-sim says so on fzm/system/safety_event,
//    and the launcher's restart policy brings the navigator back (resumed);
//  - the arm's controller (a scripted one at full speed on every joint, and
//    fzm-arm, restarted by the launcher): every joint speed exactly 0
//    within 0.3 s, likewise;
//  - fzm-sim: the navigator and the arm report STOPPED with the reason and,
//    run with --exit-on-clock-end, exit with status 3 after --peer-exit-after.
//
// The distances are measured from the newest state the test had received
// when it sent the kill: that state is older than the kill, so the figure
// is an upper bound of what the robot drove after it. Timings are asserted
// in simulated time (the states' stamps) and wall-clock bounds only with
// generous margins: the tests run on a loaded 2-core machine. Each test
// prints its figures (`stop figure:` lines) for docs/sim.md.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/types.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "fzm/dds/participant.hpp"
#include "fzm/dds/topics.hpp"
#include "fzm/testing/harness.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using fzm::testing::wait_until;
namespace msg = fzm::msg;
namespace topics = fzm::dds::topics;

std::string slurp(const fs::path& file) {
  std::ifstream in(file);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool alive(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = content.rfind(')');
  return close != std::string::npos && close + 2 < content.size() && content[close + 2] != 'Z';
}

// What the test sees on the bus, guarded.
class Observer {
 public:
  explicit Observer(int domain)
      : participant_({.domain_id = domain, .name = "stop-fault-test"}),
        state_(participant_, topics::kMobileState,
               [this](const msg::MobileState& s, const fzm::dds::SampleMeta&) {
                 std::lock_guard lock(mutex_);
                 robot_.push_back(s);
               }),
        arm_(participant_, topics::kArmState,
             [this](const msg::ArmState& s, const fzm::dds::SampleMeta&) {
               std::lock_guard lock(mutex_);
               arm_states_.push_back(s);
             }),
        safety_(participant_, topics::kSafetyEvent,
                [this](const msg::SafetyEvent& e, const fzm::dds::SampleMeta&) {
                  std::lock_guard lock(mutex_);
                  events_.push_back(e);
                }),
        nav_status_(participant_, topics::kNavStatus,
                    [this](const msg::NavigationStatus& s, const fzm::dds::SampleMeta&) {
                      std::lock_guard lock(mutex_);
                      nav_status_seen_.push_back(s.state());
                    }),
        arm_status_(participant_, topics::kArmStatus,
                    [this](const msg::ArmStatus& s, const fzm::dds::SampleMeta&) {
                      std::lock_guard lock(mutex_);
                      arm_status_seen_.push_back(s.state());
                    }),
        heartbeat_(participant_, topics::kHeartbeat,
                   [this](const msg::Heartbeat& h, const fzm::dds::SampleMeta&) {
                     std::lock_guard lock(mutex_);
                     pids_[h.name().to_string()] = h.pid();
                     all_pids_.insert(h.pid());
                   }) {}

  std::optional<msg::MobileState> newest_robot() const {
    std::lock_guard lock(mutex_);
    if (robot_.empty()) return std::nullopt;
    return robot_.back();
  }
  std::optional<msg::ArmState> newest_arm() const {
    std::lock_guard lock(mutex_);
    if (arm_states_.empty()) return std::nullopt;
    return arm_states_.back();
  }
  std::vector<msg::MobileState> robot_since(std::uint64_t step) const {
    std::lock_guard lock(mutex_);
    std::vector<msg::MobileState> out;
    for (const auto& s : robot_)
      if (s.step() > step) out.push_back(s);
    return out;
  }
  std::vector<msg::ArmState> arm_since(std::uint64_t step) const {
    std::lock_guard lock(mutex_);
    std::vector<msg::ArmState> out;
    for (const auto& s : arm_states_)
      if (s.step() > step) out.push_back(s);
    return out;
  }
  std::optional<msg::SafetyEvent> event(const std::string& source, const std::string& subject,
                                        msg::SafetyEventKind kind, std::int64_t after_wall_ns = 0) const {
    std::lock_guard lock(mutex_);
    for (const auto& e : events_)
      if (e.source().to_string() == source && e.subject().to_string() == subject && e.kind() == kind &&
          e.wall_ns() >= after_wall_ns)
        return e;
    return std::nullopt;
  }
  bool nav_status_was(msg::NavState s) const {
    std::lock_guard lock(mutex_);
    return std::find(nav_status_seen_.begin(), nav_status_seen_.end(), s) != nav_status_seen_.end();
  }
  bool arm_status_was(msg::ArmMotionState s) const {
    std::lock_guard lock(mutex_);
    return std::find(arm_status_seen_.begin(), arm_status_seen_.end(), s) != arm_status_seen_.end();
  }
  void forget_statuses() {
    std::lock_guard lock(mutex_);
    nav_status_seen_.clear();
    arm_status_seen_.clear();
  }
  std::optional<pid_t> pid_of(const std::string& name) const {
    std::lock_guard lock(mutex_);
    const auto it = pids_.find(name);
    if (it == pids_.end()) return std::nullopt;
    return it->second;
  }
  void forget_pid(const std::string& name) {
    std::lock_guard lock(mutex_);
    pids_.erase(name);
  }
  std::set<pid_t> all_pids() const {
    std::lock_guard lock(mutex_);
    return all_pids_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<msg::MobileState> robot_;
  std::vector<msg::ArmState> arm_states_;
  std::vector<msg::SafetyEvent> events_;
  std::vector<msg::NavState> nav_status_seen_;
  std::vector<msg::ArmMotionState> arm_status_seen_;
  std::map<std::string, pid_t> pids_;
  std::set<pid_t> all_pids_;
  // Last: destroyed first, so no callback runs against the vectors above.
  fzm::dds::Participant participant_;
  fzm::dds::Reader<msg::MobileState> state_;
  fzm::dds::Reader<msg::ArmState> arm_;
  fzm::dds::Reader<msg::SafetyEvent> safety_;
  fzm::dds::Reader<msg::NavigationStatus> nav_status_;
  fzm::dds::Reader<msg::ArmStatus> arm_status_;
  fzm::dds::Reader<msg::Heartbeat> heartbeat_;
};

std::int64_t wall_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

class StopFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/fzm-stop-faults-XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
    observer_ = std::make_unique<Observer>(domain_.id());
  }
  void TearDown() override {
    if (launcher_) launcher_->terminate(10s);
    // Nothing the launch started is left (pids from the heartbeats).
    if (observer_) {
      for (pid_t pid : observer_->all_pids()) {
        if (pid == ::getpid()) continue;
        EXPECT_TRUE(wait_until([&] { return !alive(pid); }, 10s)) << "pid " << pid << " still runs";
      }
    }
    observer_.reset();
    if (!HasFailure()) {
      std::error_code ec;
      fs::remove_all(dir_, ec);
    } else {
      std::cerr << "launcher output (" << output_ << "):\n" << slurp(output_) << "\n";
    }
  }

  // The navigator and the arm under `restart`, and fzm-sim.
  static std::string services(const std::string& restart) {
    return "  - name: navigator\n    command: fzm-navigator\n"
           "    args: [--exit-on-clock-end, --escape, \"off\", --log-level, warn]\n"
           "    required: false\n    restart: " +
           restart +
           "\n"
           "  - name: arm\n    command: fzm-arm\n"
           "    args: [--exit-on-clock-end, --log-level, warn]\n"
           "    required: false\n    restart: " +
           restart + "\n";
  }

  // `fzm launch` of `controllers` (deployment entries) and fzm-sim.
  void launch(const std::string& controllers, bool optional_sim) {
    const std::string scenario = std::string(FZM_SOURCE_DIR) + "/tests/faults/data/stop_hall.yaml";
    const fs::path file = dir_ / "stop.yaml";
    std::ofstream(file) << "name: stop_faults\nstop_grace_s: 3\nprocesses:\n"
                        << controllers << "  - name: sim\n    command: fzm-sim\n"
                        << "    args: [--scenario, " << scenario
                        << ", --min-subscribers, \"2\", --log-level, warn]\n"
                        << (optional_sim ? "    required: false\n" : "");
    fzm::process::Spec spec;
    spec.argv = fzm::testing::command_for("fzm", {"launch", file.string()});
    spec.env = {{"FZM_DOMAIN", domain_.str()}};
    spec.output = fzm::process::Output::kFile;
    output_ = dir_ / "launcher.out";
    spec.output_file = output_.string();
    launcher_ = std::make_unique<fzm::process::Child>(fzm::process::Child::spawn(spec));
  }

  // SIGKILLs the arm's controller `name` once `moving` holds for the newest
  // state, and measures the stop.
  void kill_arm_controller(const std::string& name, const std::function<bool(const msg::ArmState&)>& moving,
                           const std::string& what) {
    ASSERT_TRUE(wait_until(
        [&] {
          const auto s = observer_->newest_arm();
          return s && s->joint_velocity_radps().size() == 3 && moving(*s);
        },
        60s))
        << "the arm never got up to speed";
    const pid_t arm = pid_of(name);
    ASSERT_GT(arm, 0);
    observer_->forget_pid(name);
    const auto before = observer_->newest_arm();
    ASSERT_TRUE(before);
    ASSERT_EQ(::kill(arm, SIGKILL), 0);

    std::optional<msg::ArmState> rest;
    ASSERT_TRUE(wait_until(
        [&] {
          for (const auto& s : observer_->arm_since(before->step()))
            if (max_abs(s.joint_velocity_radps()) == 0.0) {
              rest = s;
              return true;
            }
          return false;
        },
        10s))
        << "the arm's joints never reached exactly 0";
    const double stop_s = static_cast<double>(rest->stamp_ns() - before->stamp_ns()) * 1e-9;
    std::ostringstream speeds;
    for (double w : before->joint_velocity_radps()) speeds << " " << w * 180.0 / M_PI;
    std::cout << "stop figure: " << what << " SIGKILL, joint speeds (deg/s)" << speeds.str()
              << ": every joint exactly 0 " << stop_s
              << " s (simulated) after the newest state before the kill\n";
    EXPECT_LE(stop_s, 0.3);
    // Exactly 0, and it stays there (for the next second, or until a restart commands it).
    for (const auto& s : observer_->arm_since(rest->step())) {
      if (s.stamp_ns() - rest->stamp_ns() < 500'000'000) {
        EXPECT_EQ(max_abs(s.joint_velocity_radps()), 0.0);
      }
    }
    ASSERT_TRUE(wait_until(
        [&] { return observer_->event("fzm-sim", "arm/adept", msg::SAFETY_AT_REST).has_value(); }, 5s));
    EXPECT_TRUE(observer_->event("fzm-sim", "arm/adept", msg::SAFETY_COMMAND_TIMEOUT));
  }

  // The robot cruising at 0.5 m/s (and the arm under way).
  void wait_for_cruise() {
    ASSERT_TRUE(wait_until(
        [&] {
          const auto s = observer_->newest_robot();
          return s && s->speed_mps() >= 0.49;
        },
        60s))
        << "the robot never reached 0.5 m/s";
  }

  pid_t pid_of(const std::string& name) {
    std::optional<pid_t> pid;
    EXPECT_TRUE(wait_until([&] { return (pid = observer_->pid_of(name)).has_value(); }, 20s)) << name;
    return pid.value_or(0);
  }

  fzm::testing::DomainLease domain_;
  fs::path dir_;
  fs::path output_;
  std::unique_ptr<Observer> observer_;
  std::unique_ptr<fzm::process::Child> launcher_;
};

TEST_F(StopFaults, NavigatorKilledAtHalfAMetrePerSecond) {
  launch(services("{policy: on-failure, limit: 2, backoff_s: 2}"), false);
  wait_for_cruise();
  const pid_t nav = pid_of("fzm-navigator");
  ASSERT_GT(nav, 0);
  observer_->forget_pid("fzm-navigator");
  const auto before = observer_->newest_robot();
  ASSERT_TRUE(before);
  const std::int64_t kill_wall = wall_now_ns();
  ASSERT_EQ(::kill(nav, SIGKILL), 0);

  // At rest: the first state after the kill with speed exactly 0.
  std::optional<msg::MobileState> rest;
  ASSERT_TRUE(wait_until(
      [&] {
        for (const auto& s : observer_->robot_since(before->step()))
          if (s.speed_mps() == 0.0) {
            rest = s;
            return true;
          }
        return false;
      },
      10s))
      << "the robot never stopped";
  const double driven =
      std::hypot(rest->pose().x_m() - before->pose().x_m(), rest->pose().y_m() - before->pose().y_m());
  const double stop_s = static_cast<double>(rest->stamp_ns() - before->stamp_ns()) * 1e-9;
  std::cout << "stop figure: navigator SIGKILL at " << before->speed_mps() << " m/s: " << driven
            << " m driven, at rest " << stop_s << " s (simulated) after the newest state before the kill\n";
  EXPECT_LE(driven, 0.15);
  EXPECT_LE(stop_s, 0.5);
  // It stays at rest until a navigator is back.
  const auto timeout =
      observer_->event("fzm-sim", "robot/r1", msg::SAFETY_COMMAND_TIMEOUT, kill_wall - 1'000'000'000);
  ASSERT_TRUE(wait_until(
      [&] { return observer_->event("fzm-sim", "robot/r1", msg::SAFETY_AT_REST).has_value(); }, 5s));
  ASSERT_TRUE(timeout) << "no command-timeout event from fzm-sim";
  EXPECT_NE(std::string(timeout->reason()).find("no command"), std::string::npos) << timeout->reason();
  EXPECT_GT(timeout->speed(), 0.4);

  // The launcher restarts the navigator (on-failure): the robot drives again.
  ASSERT_TRUE(wait_until(
      [&] { return observer_->event("fzm-sim", "robot/r1", msg::SAFETY_COMMAND_RESUMED).has_value(); }, 60s))
      << "the restarted navigator never commanded the robot";
  EXPECT_TRUE(wait_until(
      [&] {
        const auto s = observer_->newest_robot();
        return s && s->speed_mps() > 0.1;
      },
      20s));
  const pid_t again = pid_of("fzm-navigator");
  EXPECT_NE(again, nav);
}

TEST_F(StopFaults, ArmKilledAtFullSpeed) {
  // Every joint at its full speed (60, 90, 120 deg/s): a scripted controller
  // commanding tau = 1 (the fuzzy controller's own largest command is lower).
  const std::vector<double> full{60.0 * M_PI / 180.0, 90.0 * M_PI / 180.0, 120.0 * M_PI / 180.0};
  launch("  - name: controller\n    command: " + fzm::testing::bin_dir() +
             "/fzm-test-controller\n    args: [--mode, fixed, --tau, \"1,1,1\", --log-level, warn]\n"
             "    required: false\n",
         false);
  kill_arm_controller(
      "fzm-test-controller",
      [&](const msg::ArmState& s) {
        for (std::size_t j = 0; j < 3; ++j)
          if (s.joint_velocity_radps()[j] < 0.99 * full[j]) return false;
        return true;
      },
      "arm at full speed, its controller");
}

TEST_F(StopFaults, ArmControllerKilledAndRestarted) {
  // fzm-arm sweeping joint 1 at its own speed; the launcher restarts it.
  launch(services("{policy: on-failure, limit: 1, backoff_s: 2}"), false);
  kill_arm_controller(
      "fzm-arm", [](const msg::ArmState& s) { return std::abs(s.joint_velocity_radps()[0]) >= 0.5; },
      "fzm-arm");
  ASSERT_TRUE(wait_until(
      [&] { return observer_->event("fzm-sim", "arm/adept", msg::SAFETY_COMMAND_RESUMED).has_value(); }, 40s))
      << "the restarted fzm-arm never commanded the arm";
}

TEST_F(StopFaults, SimulatorKilledMidMission) {
  // No restarts: the navigator and the arm must end by themselves.
  launch(services("never"), true);
  wait_for_cruise();
  const pid_t sim = pid_of("fzm-sim");
  ASSERT_GT(sim, 0);
  observer_->forget_statuses();
  const auto kill_time = std::chrono::steady_clock::now();
  ASSERT_EQ(::kill(sim, SIGKILL), 0);

  // STOPPED with the reason, within the peer timeout (1.5 s) and a margin.
  ASSERT_TRUE(wait_until(
      [&] {
        return observer_->event("fzm-navigator", "robot/r1", msg::SAFETY_PEER_SILENT).has_value() &&
               observer_->event("fzm-arm", "arm/adept", msg::SAFETY_PEER_SILENT).has_value();
      },
      15s))
      << "no peer-silent event from the navigator and the arm";
  const auto reported = std::chrono::duration<double>(std::chrono::steady_clock::now() - kill_time).count();
  const auto nav = observer_->event("fzm-navigator", "robot/r1", msg::SAFETY_PEER_SILENT);
  EXPECT_NE(std::string(nav->reason()).find("fzm-sim silent"), std::string::npos) << nav->reason();
  EXPECT_GE(nav->since_s(), 1.5);
  EXPECT_TRUE(wait_until([&] { return observer_->nav_status_was(msg::NAV_STOPPED); }, 5s));
  EXPECT_TRUE(wait_until([&] { return observer_->arm_status_was(msg::ARM_STOPPED); }, 5s));

  // --exit-on-clock-end: both exit with status 3 after 5 s of silence; the
  // launch then ends by itself (3: optional processes failed).
  const auto status = launcher_->wait_for(40s);
  ASSERT_TRUE(status) << "the launch did not end by itself";
  const auto ended = std::chrono::duration<double>(std::chrono::steady_clock::now() - kill_time).count();
  std::cout << "stop figure: fzm-sim SIGKILL: peer loss reported after " << reported
            << " s, the launch ended " << ended << " s after the kill\n";
  EXPECT_EQ(status->shell_code(), 3);
  const std::string out = slurp(output_);
  EXPECT_NE(out.find("navigator: exited with code 3"), std::string::npos) << out;
  EXPECT_NE(out.find("arm: exited with code 3"), std::string::npos) << out;
  launcher_.reset();
}

TEST_F(StopFaults, SimulatorFrozenThenBack) {
  // SIGSTOP for 3 s (past the 1.5 s peer timeout, before the 5 s exit), then
  // SIGCONT: STOPPED with the reason, then resumed; nobody exits.
  launch(services("never"), false);
  wait_for_cruise();
  const pid_t sim = pid_of("fzm-sim");
  ASSERT_GT(sim, 0);
  ASSERT_EQ(::kill(sim, SIGSTOP), 0);
  const bool lost = wait_until(
      [&] {
        return observer_->event("fzm-navigator", "robot/r1", msg::SAFETY_PEER_SILENT).has_value() &&
               observer_->event("fzm-arm", "arm/adept", msg::SAFETY_PEER_SILENT).has_value();
      },
      3s);
  ASSERT_EQ(::kill(sim, SIGCONT), 0);
  ASSERT_TRUE(lost) << "no peer-silent event while fzm-sim was stopped";
  ASSERT_TRUE(wait_until(
      [&] {
        return observer_->event("fzm-navigator", "robot/r1", msg::SAFETY_PEER_RESUMED).has_value() &&
               observer_->event("fzm-arm", "arm/adept", msg::SAFETY_PEER_RESUMED).has_value();
      },
      15s))
      << "no peer-resumed event once fzm-sim was back";
  // Driving again (the robot braked while nobody commanded it).
  EXPECT_TRUE(wait_until(
      [&] {
        const auto s = observer_->newest_robot();
        return s && s->speed_mps() >= 0.45;
      },
      20s));
  EXPECT_TRUE(launcher_->running());
  EXPECT_EQ(slurp(output_).find("exited with code 3"), std::string::npos) << slurp(output_);
}

}  // namespace
