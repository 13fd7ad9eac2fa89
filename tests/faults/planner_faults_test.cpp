// Fault tests of the planner's levels (issue 15, items 1 and 5): experiment 3
// in real time over DDS, under `fzm launch` with a restart policy, and one
// planner level killed with SIGKILL mid-mission (the robot in C2). What must
// hold whatever the timing (a loaded 2-core machine: outcomes, not timings):
//
//   - the launcher restarts the killed level and the mission arrives;
//   - no false arrival: whenever MISSION_ARRIVED is seen, the robot's pose
//     (fzm/mobile/state, the simulator's ground truth) is within 0.5 m of
//     the bookcase, and fzm-sim's own summary agrees;
//   - a restarted geometric level resumes at the step the robot is in (no
//     step report of R1 or J1 after the kill);
//   - 0 collisions, and nothing left running once the launcher is gone.
//
// On d6b2bc5 the topological case ended "arrived at bookcase" 7.85 m from it
// (the new instance read the old plan's latched step reports), and the
// geometric case began the plan again at step 0 (traverse-room R1).
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include "fzm/dds/participant.hpp"
#include "fzm/sim/summary.hpp"
#include "fzm/testing/harness.hpp"

namespace fzm::faults {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using fzm::testing::bin_dir;
using fzm::testing::command_for;

const std::string kOffice = std::string(FZM_SOURCE_DIR) + "/scenarios/office/";
constexpr double kGoalX = 24.6, kGoalY = 13.0;  // R4/bookcase in the world
constexpr double kTolerance = 0.5;              // the scenario's goal tolerance

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A process's parent pid and command line, from /proc (nullopt once gone).
struct ProcInfo {
  pid_t ppid = 0;
  std::vector<std::string> argv;
};
std::optional<ProcInfo> proc_info(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return std::nullopt;
  // pid (comm) state ppid ...: comm may hold blanks, so read after the last ')'.
  const auto close = line.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream rest(line.substr(close + 1));
  std::string state;
  ProcInfo info;
  rest >> state >> info.ppid;
  if (state == "Z") return std::nullopt;  // a zombie has ended
  std::ifstream cmd("/proc/" + std::to_string(pid) + "/cmdline");
  std::string arg;
  while (std::getline(cmd, arg, '\0')) info.argv.push_back(arg);
  return info;
}

// The launcher's children now, by pid.
std::map<pid_t, ProcInfo> children_of(pid_t parent) {
  std::map<pid_t, ProcInfo> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(name));
    if (auto info = proc_info(pid); info && info->ppid == parent) out.emplace(pid, std::move(*info));
  }
  return out;
}

bool alive(pid_t pid) {
  return ::kill(pid, 0) == 0 || errno != ESRCH;
}

// Which planner this child is: "topological", "geometric", "both", or "" for another program.
std::string planner_level(const ProcInfo& p) {
  if (p.argv.empty() || fs::path(p.argv.front()).filename() != "fzm-planner") return "";
  for (std::size_t i = 0; i + 1 < p.argv.size(); ++i)
    if (p.argv[i] == "--level") return p.argv[i + 1];
  return "both";
}

// What the test sees on the topics.
struct Watcher {
  explicit Watcher(int domain)
      : participant({.domain_id = domain, .name = "planner-faults"}),
        states(participant, dds::topics::kMobileState,
               [this](const msg::MobileState& s, const dds::SampleMeta&) {
                 std::lock_guard lock(mutex);
                 x = s.pose().x_m();
                 y = s.pose().y_m();
                 have_pose = true;
               }),
        statuses(participant, dds::topics::kMissionStatus,
                 [this](const msg::MissionStatus& s, const dds::SampleMeta&) {
                   std::lock_guard lock(mutex);
                   status.push_back(s);
                   if (s.state() == msg::MISSION_ARRIVED && have_pose)
                     arrivals.push_back(std::hypot(x - kGoalX, y - kGoalY));
                 }),
        steps(participant, dds::topics::kStepStatus,
              [this](const msg::StepStatus& s, const dds::SampleMeta&) {
                std::lock_guard lock(mutex);
                if (killed)
                  after_kill.push_back(s);
                else
                  before_kill = s;
              }) {}

  bool in_c2_heading_east() {
    std::lock_guard lock(mutex);
    return have_pose && x > 11.0 && x < 19.0 && y > 7.0 && y < 9.0;
  }

  dds::Participant participant;
  std::mutex mutex;  // guards what follows
  double x = 0.0, y = 0.0;
  bool have_pose = false;
  bool killed = false;
  std::vector<msg::MissionStatus> status;
  std::vector<double> arrivals;  // the robot's distance to the goal at each MISSION_ARRIVED seen
  std::optional<msg::StepStatus> before_kill;  // the newest step report before the kill
  std::vector<msg::StepStatus> after_kill;
  dds::Reader<msg::MobileState> states;
  dds::Reader<msg::MissionStatus> statuses;
  dds::Reader<msg::StepStatus> steps;
};

class PlannerFaults : public ::testing::Test {
 protected:
  PlannerFaults() : dir_(fs::temp_directory_path() / ("fzm-planner-faults-" + domain_.str())) {
    fs::create_directories(dir_);
  }
  ~PlannerFaults() override { fs::remove_all(dir_); }

  // The deployment: the planner as `levels` (each restarted on failure),
  // the navigator, fzm-sim in real time at twice the wall clock (the one
  // required process). Twice: the mission's 62 simulated seconds in 31 s of
  // CI's time, and still a 25 ms step for a navigator that needs < 1 ms.
  fs::path deployment(const std::vector<std::string>& levels) {
    std::ostringstream f;
    f << "name: planner-faults\nstop_grace_s: 3\nprocesses:\n";
    for (const auto& level : levels) {
      f << "  - name: " << (level == "both" ? "planner" : level) << "\n"
        << "    command: fzm-planner\n"
        << "    args: [--map, " << kOffice << "map.yaml, --exit-on-clock-end, --log-level, info"
        << (level == "both" ? "" : ", --level, " + level) << "]\n"
        << "    required: false\n"
        << "    restart: {policy: on-failure, limit: 2, backoff_s: 0.5}\n";
    }
    f << "  - name: navigator\n"
      << "    command: fzm-navigator\n"
      << "    args: [--exit-on-clock-end, --escape, \"off\", --log-level, warn]\n"
      << "    required: false\n"
      // Step 0 waits for every planner level, the navigator and this test to read the states.
      << "  - name: sim\n"
      << "    command: fzm-sim\n"
      << "    args: [--scenario, " << kOffice
      << "exp3.yaml, --mode, realtime, --realtime-factor, \"2\", --step-limit, \"3000\", "
      << "--min-subscribers, \"" << levels.size() + 2 << "\", --summary, " << (dir_ / "summary.json").string()
      << ", --log-level, warn]\n";
    const fs::path file = dir_ / "deploy.yaml";
    std::ofstream(file) << f.str();
    return file;
  }

  // Runs the deployment, kills `victim` (a planner level) once the robot is
  // in C2, and checks everything the header says.
  void run(const std::vector<std::string>& levels, const std::string& victim) {
    auto& launch = procs_.start("launch", command_for("fzm", {"launch", deployment(levels).string()}));
    const pid_t launcher = launch.pid();
    std::set<pid_t> seen;  // every child the launcher had
    auto look = [&] {
      auto now = children_of(launcher);
      for (const auto& [pid, info] : now) seen.insert(pid);
      return now;
    };
    auto find = [&](const std::string& level) -> std::optional<pid_t> {
      for (const auto& [pid, info] : look())
        if (planner_level(info) == level) return pid;
      return std::nullopt;
    };

    // Mid-mission: the robot in C2, some 30 simulated seconds into experiment 3.
    ASSERT_TRUE(fzm::testing::wait_until(
        [&] {
          look();
          return watch_.in_c2_heading_east() || !launch.running();
        },
        120s, 50ms))
        << "the robot never reached C2";
    ASSERT_TRUE(launch.running()) << "the launcher ended before the kill";
    const auto target = find(victim);
    ASSERT_TRUE(target.has_value()) << "no fzm-planner (" << victim << ") under the launcher";
    {
      std::lock_guard lock(watch_.mutex);
      watch_.killed = true;
      std::cout << "[test] SIGKILL fzm-planner (" << victim << ", pid " << *target << ") with the robot at ("
                << watch_.x << ", " << watch_.y << ")" << std::endl;
    }
    ASSERT_EQ(::kill(*target, SIGKILL), 0);

    // The launcher restarts it.
    std::optional<pid_t> again;
    EXPECT_TRUE(fzm::testing::wait_until(
        [&] {
          again = find(victim);
          return (again && *again != *target) || !launch.running();
        },
        30s, 50ms))
        << "the killed level was not restarted";

    // The run ends by itself: the mission's goal met, or the step limit.
    std::optional<process::ExitStatus> ended;
    EXPECT_TRUE(fzm::testing::wait_until(
        [&] {
          look();
          ended = launch.wait_for(0ms);
          return ended.has_value();
        },
        200s, 100ms))
        << "the deployment did not end within 200 s of the kill";
    if (!ended) return;  // the harness stops it
    EXPECT_EQ(ended->shell_code(), 0) << "fzm launch: 0 = fzm-sim met the scenario's goal";

    // Ground truth: the simulator's summary.
    const fs::path summary_file = dir_ / "summary.json";
    ASSERT_TRUE(fs::exists(summary_file)) << "no summary from fzm-sim";
    const sim::Summary summary = sim::summary_from_json(read_text(summary_file));
    std::cout << "[test] " << sim::to_text(summary) << std::endl;
    EXPECT_EQ(summary.collisions, 0u);
    EXPECT_TRUE(summary.goals_met);
    ASSERT_EQ(summary.goals.size(), 1u);
    EXPECT_LE(summary.goals[0].distance, kTolerance) << "fzm-sim was told arrived; the robot was elsewhere";

    std::lock_guard lock(watch_.mutex);
    ASSERT_FALSE(watch_.status.empty());
    const msg::MissionStatus& last = watch_.status.back();
    EXPECT_EQ(last.state(), msg::MISSION_ARRIVED) << last.reason();
    ASSERT_FALSE(watch_.arrivals.empty()) << "no MISSION_ARRIVED seen";
    for (double d : watch_.arrivals)
      EXPECT_LE(d, kTolerance) << "a false arrival, " << d << " m from the goal";
    if (victim != "geometric") {
      // The restarted topological level's own epoch, greater than the first one's.
      EXPECT_GT(last.epoch(), watch_.status.front().epoch()) << "the arrival came from the killed instance";
    } else {
      // Resumed where the robot was (C2 onwards: step 3, traverse-corridor
      // C2, of experiment 3's eight-step plan), not at R1: the reports on the plan in force at the kill (a
      // replan after it, if any, counts its steps from 0 again).
      ASSERT_TRUE(watch_.before_kill.has_value());
      const auto& at_kill = *watch_.before_kill;
      for (const auto& s : watch_.after_kill) {
        if (s.epoch() != at_kill.epoch() || s.request_id() != at_kill.request_id() ||
            s.revision() != at_kill.revision())
          continue;
        EXPECT_GE(s.step_index(), 3u) << "after the restart: step " << s.step_index() << " " << s.reason();
      }
    }
    // Nothing left running: every process the launcher ever had, and its group.
    for (pid_t pid : seen) {
      EXPECT_FALSE(alive(pid) && proc_info(pid).has_value()) << "pid " << pid << " still running";
      EXPECT_TRUE(::kill(-pid, 0) != 0 && errno == ESRCH) << "process group " << pid << " still has members";
    }
  }

  fzm::testing::DomainLease domain_;
  fs::path dir_;
  fzm::testing::ProcessGroup procs_{domain_.id()};
  Watcher watch_{domain_.id()};
};

// The levels as two processes (exp3_split_levels): the topological one killed.
TEST_F(PlannerFaults, SplitTopologicalLevelKilledMidMission) {
  run({"topological", "geometric"}, "topological");
}

// The levels as two processes: the geometric one killed.
TEST_F(PlannerFaults, SplitGeometricLevelKilledMidMission) {
  run({"topological", "geometric"}, "geometric");
}

// One fzm-planner with both levels, killed.
TEST_F(PlannerFaults, JoinedPlannerKilledMidMission) {
  run({"both"}, "both");
}

}  // namespace
}  // namespace fzm::faults
