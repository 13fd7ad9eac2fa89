// fzm-bench-fleet (issue 20, item 4): N robots in one world, each with its own
// navigator, in lockstep over DDS, in two deployments: one fzm-navigator
// per robot (--robot rK --lockstep-name navK) and one serving every robot by
// key. Per run: fzm-sim and the navigators as child processes on a leased
// DDS domain (the factory's default profile: nothing leaves 127.0.0.1); the
// scenario written here (fleet.hpp); the figures from fzm-sim's summary
// (steps, wall times, the barrier's wait) and from the children's CPU time
// (wait4 at their exit; their CPU clocks sampled when fzm-sim logs the end
// of step 0 and the end of its last step). This process only watches: it has
// no DDS participant and sleeps in poll(). docs/navigator.md, "Fleet".
#include <poll.h>
#include <time.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "fleet.hpp"
#include "fzm/dds/domain_lease.hpp"
#include "fzm/process/binaries.hpp"
#include "fzm/process/child.hpp"
#include "fzm/process/line_splitter.hpp"
#include "fzm/sim/loader.hpp"
#include "fzm/sim/summary.hpp"

namespace {

namespace fs = std::filesystem;
namespace fleet = fzm::bench::fleet;
using fzm::process::Child;
using fzm::process::ExitStatus;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

struct Options {
  std::vector<int> robots{1, 4, 16, 64};
  std::uint64_t steps = 200;
  std::vector<std::string> deployments{"per-robot", "shared"};
  bool json = false;
  std::string work_dir;  // empty: a temporary one, removed when every run succeeded
  double run_timeout_s = 900;
  double startup_timeout_s = 180;
  double step_timeout_s = 10;  // fzm-sim's default when participants are named
  std::string navigator_args;
};

// The lines of fzm-sim's log the CPU counts start and stop at (sim/dds/src/node.cpp).
constexpr std::string_view kSteppingStarts = "step 0 answered, stepping from";
constexpr std::string_view kSteppingEnds = "stepping ended after step";

// A process's CPU time so far, all its threads (its POSIX CPU clock).
std::optional<double> cpu_clock_s(pid_t pid) {
  clockid_t clock;
  timespec ts{};
  if (::clock_getcpuclockid(pid, &clock) != 0 || ::clock_gettime(clock, &ts) != 0) return std::nullopt;
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Proc {
  std::string name;
  Child child;
  std::optional<double> cpu_at_start, cpu_at_end;  // sampled at the two lines above
  std::optional<ExitStatus> status;
  double cpu_total() const { return status ? status->user_cpu_s + status->sys_cpu_s : 0.0; }
};

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", &tm);
  return buf;
}

std::chrono::milliseconds ms(double s) {
  return std::chrono::milliseconds(static_cast<long long>(s * 1000));
}

class Run {
 public:
  Run(const Options& opt, fleet::Deployment d, int robots, const fs::path& dir)
      : opt_(opt), dir_(dir), f_{.deployment = d, .robots = robots, .steps_requested = opt.steps} {}

  fleet::Figures go() {
    try {
      execute();
    } catch (const std::exception& e) {
      fail(e.what());
    }
    for (auto& p : procs_) {  // whatever happened, nothing is left running
      if (!p.status) p.status = p.child.terminate(1000ms);
    }
    account();
    return f_;
  }

 private:
  void fail(const std::string& why) {
    if (f_.failure.empty()) f_.failure = why;
  }

  void execute() {
    fs::create_directories(dir_);
    const fs::path scenario = dir_ / "scenario.yaml", summary = dir_ / "summary.json";
    {
      std::ofstream out(scenario);
      out << fleet::scenario_yaml(f_.robots, opt_.steps, f_.deployment, opt_.startup_timeout_s,
                                  opt_.step_timeout_s);
      if (!out) throw std::runtime_error("cannot write " + scenario.string());
    }
    // Loaded here first, so that a bad scenario is this program's error, named.
    (void)fzm::sim::load_scenario_file(scenario.string());

    fzm::dds::DomainLease domain;
    const std::map<std::string, std::string> env{{"FZM_DOMAIN", domain.str()}};
    const std::vector<std::string> bin{fzm::process::self_dir()};

    auto sim_argv = fzm::process::command_for("fzm-sim", bin);
    sim_argv.insert(sim_argv.end(),
                    {"--scenario", scenario.string(), "--summary", summary.string(), "--log-level", "info"});
    procs_.push_back(
        {"fzm-sim", Child::spawn({sim_argv, env, "", fzm::process::Output::kPipe, ""}), {}, {}, {}});
    const auto extra = fzm::process::split_command_line(opt_.navigator_args);
    const auto names = fleet::participants(f_.deployment, f_.robots);
    for (std::size_t k = 0; k < names.size(); ++k) {
      auto argv = fzm::process::command_for("fzm-navigator", bin);
      if (f_.deployment == fleet::Deployment::kPerRobot) {
        const std::string robot = "r" + std::to_string(k + 1);
        argv.insert(argv.end(), {"--robot", robot, "--lockstep-name", names[k], "--name", names[k]});
      }
      argv.insert(argv.end(), {"--exit-on-clock-end", "--log-level", "warn"});
      argv.insert(argv.end(), extra.begin(), extra.end());
      procs_.push_back(
          {names[k],
           Child::spawn({argv, env, "", fzm::process::Output::kFile, (dir_ / (names[k] + ".log")).string()}),
           {},
           {},
           {}});
    }
    f_.processes = static_cast<int>(procs_.size());
    if (!watch_sim()) return;  // go() stops what still runs
    // The navigators end by themselves at the clock's end (--exit-on-clock-end).
    const auto until = Clock::now() + 30s;
    for (std::size_t i = 1; i < procs_.size(); ++i) {
      auto& p = procs_[i];
      if (!p.status)
        p.status = p.child.wait_for(std::chrono::duration_cast<std::chrono::milliseconds>(
            std::max(until - Clock::now(), Clock::duration(0))));
      if (!p.status) {
        fail(p.name + " did not end by itself within 30 s of fzm-sim's end");
      } else if (!p.status->success()) {
        fail(p.name + " " + p.status->describe());
      }
    }
    read_summary(summary);
  }

  // Until fzm-sim ends: its log to sim.log, the CPU samples at its two lines,
  // and an early end of any navigator (then the run is over: stop it all).
  // False when the run cannot go on.
  bool watch_sim() {
    Proc& sim = procs_.front();
    bool stepped = false;  // its last step is done: the navigators may end now
    std::ofstream log(dir_ / "fzm-sim.log");
    auto on_line = [&](std::string_view line) {
      log << line << std::endl;  // flushed: a run in progress can be followed
      if (line.find(kSteppingStarts) != std::string_view::npos) sample(&Proc::cpu_at_start);
      if (line.find(kSteppingEnds) != std::string_view::npos) {
        sample(&Proc::cpu_at_end);
        stepped = true;
      }
    };
    fzm::process::LineSplitter out(on_line), err(on_line);
    const auto deadline = Clock::now() + ms(opt_.run_timeout_s);
    bool out_open = true, err_open = true;
    while (out_open || err_open || !sim.status) {
      pollfd fds[2] = {{sim.child.stdout_fd(), out_open ? short(POLLIN) : short(0), 0},
                       {sim.child.stderr_fd(), err_open ? short(POLLIN) : short(0), 0}};
      ::poll(fds, 2, 50);
      if (out_open && (fds[0].revents & (POLLIN | POLLHUP | POLLERR))) out_open = out.read_from(fds[0].fd);
      if (err_open && (fds[1].revents & (POLLIN | POLLHUP | POLLERR))) err_open = err.read_from(fds[1].fd);
      if (!sim.status) sim.status = sim.child.poll();
      if (Clock::now() > deadline) {
        if (sim.status) break;  // ended, but something it started holds its output open
        fail("fzm-sim did not end within --run-timeout " + std::to_string(opt_.run_timeout_s) + " s");
        return false;
      }
      if (sim.status || stepped) continue;  // drain what it wrote last; the navigators may end now
      for (std::size_t i = 1; i < procs_.size(); ++i) {
        auto& p = procs_[i];
        if (!p.status && (p.status = p.child.poll())) {
          fail(p.name + " ended before fzm-sim's last step: " + p.status->describe());
          return false;
        }
      }
    }
    out.flush();
    err.flush();
    // Exit status = the end reason (docs/sim.md): 3 is the step limit.
    if (sim.status->shell_code() != 3) fail("fzm-sim " + sim.status->describe() + " (3 = the step limit)");
    return true;
  }

  void sample(std::optional<double> Proc::*when) {
    for (auto& p : procs_)
      if (!p.status) p.*when = cpu_clock_s(p.child.pid());
  }

  void read_summary(const fs::path& file) {
    std::ifstream in(file);
    if (!in) {
      fail("no summary from fzm-sim");
      return;
    }
    std::stringstream text;
    text << in.rdbuf();
    const auto s = fzm::sim::summary_from_json(text.str());
    f_.end_reason = fzm::sim::to_string(s.end);
    f_.steps = s.steps;
    f_.lockstep_timeouts = s.lockstep_timeouts;
    f_.collisions = s.collisions;
    f_.wall_time_s = s.wall_time_s;
    f_.startup_wall_s = s.startup_wall_s;
    f_.stepping_wall_s = s.stepping_wall_s;
    f_.barrier_wait_s = s.barrier_wait_s;
    if (s.steps != opt_.steps)
      fail("ran " + std::to_string(s.steps) + " of " + std::to_string(opt_.steps) + " steps");
    if (s.lockstep_timeouts != 0) fail(std::to_string(s.lockstep_timeouts) + " lockstep step(s) timed out");
  }

  void account() {
    f_.cpu_s = f_.sim_cpu_s = f_.navigator_cpu_s = 0;
    double stepping = 0;
    bool sampled = true;
    for (std::size_t i = 0; i < procs_.size(); ++i) {
      const auto& p = procs_[i];
      const double total = p.cpu_total();
      f_.cpu_s += total;
      (i == 0 ? f_.sim_cpu_s : f_.navigator_cpu_s) += total;
      if (!p.cpu_at_start) {
        sampled = false;
        continue;
      }
      // Ended before the second sample (it raced fzm-sim's last line): its
      // total, exit included, is the upper bound used.
      stepping += p.cpu_at_end.value_or(total) - *p.cpu_at_start;
    }
    if (sampled && !procs_.empty()) f_.stepping_cpu_s = stepping;
    f_.ok = f_.failure.empty();
  }

  const Options& opt_;
  fs::path dir_;
  fleet::Figures f_;
  std::vector<Proc> procs_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Fleet benchmark: N robots in one world with their navigators in lockstep over DDS, one fzm-navigator "
      "per "
      "robot and one shared by all, side by side: steps/s, CPU per robot-step, the barrier's share of a step",
      "fzm-bench-fleet"};
  Options opt;
  app.add_option("--robots", opt.robots, "fleet sizes to run, comma-separated")
      ->delimiter(',')
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  app.add_option("--steps", opt.steps, "lockstep steps per run (the scenario's step limit)")
      ->check(CLI::Range(2, 1000000))
      ->capture_default_str();
  app.add_option("--deployments", opt.deployments,
                 "per-robot (one fzm-navigator per robot) and/or shared (one for all), comma-separated")
      ->delimiter(',')
      ->check(CLI::IsMember({"per-robot", "shared"}))
      ->capture_default_str();
  app.add_flag("--json", opt.json, "print one JSON object instead of the table");
  app.add_option("--work-dir", opt.work_dir,
                 "keep each run's scenario, summary and logs here (default: a temporary directory, removed "
                 "when every run succeeded)");
  app.add_option("--run-timeout", opt.run_timeout_s,
                 "seconds one run may take before it is stopped and failed")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option(
         "--startup-timeout", opt.startup_timeout_s,
         "the scenario's clock.startup_timeout_s: how long fzm-sim waits for the navigators before step 0")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option(
         "--step-timeout", opt.step_timeout_s,
         "the scenario's clock.step_timeout_s: how long fzm-sim waits for one step's answers (a run with a "
         "timed-out step fails)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option(
      "--navigator-args", opt.navigator_args,
      "more arguments for every fzm-navigator, as one shell-quoted string (e.g. \"--escape off\")");
  CLI11_PARSE(app, argc, argv);

  std::string command = "fzm-bench-fleet";
  for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
  const std::string date = utc_now();
  bool temporary = opt.work_dir.empty();
  fs::path root;
  if (temporary) {
    std::string tmpl = (fs::temp_directory_path() / "fzm-bench-fleet-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) {
      std::perror("fzm-bench-fleet: mkdtemp");
      return 1;
    }
    root = tmpl;
  } else {
    root = opt.work_dir;
  }
  std::vector<fleet::Figures> runs;
  try {
    for (int n : opt.robots) {
      for (const auto& name : opt.deployments) {
        const auto d = *fleet::deployment_from(name);
        if (!opt.json) std::fprintf(stderr, "fzm-bench-fleet: %d robot(s), %s ...\n", n, name.c_str());
        runs.push_back(Run(opt, d, n, root / (name + "-" + std::to_string(n))).go());
        const auto& r = runs.back();
        if (!r.ok)
          std::fprintf(stderr, "fzm-bench-fleet: %d robot(s), %s: %s\n", n, name.c_str(), r.failure.c_str());
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fzm-bench-fleet: %s\n", e.what());
    return 1;
  }
  bool all_ok = true;
  for (const auto& r : runs) all_ok = all_ok && r.ok;
  if (opt.json) {
    std::cout << fleet::json(runs, command, date) << std::endl;
  } else {
    std::cout
        << "\nfzm-bench-fleet, " << date << ": " << command << "\n\n"
        << fleet::table(runs)
        << "\nsteps/s (run) = steps / fzm-sim's wall_time_s; (stepping) = steps 1.. / stepping_wall_s (after "
           "step 0, whose barrier waits for every process to start); robot-steps/s = robots x steps/s "
           "(stepping); CPU = user + sys of every process (run: wait4 at exit / (robots x steps); stepping: "
           "CPU clocks from the end of step 0 to the end of the last step / (robots x (steps - 1))); barrier "
           "share = barrier_wait_s / stepping_wall_s (fzm-sim waiting for the answers).\n";
  }
  if (temporary && all_ok) {
    std::error_code ec;
    fs::remove_all(root, ec);
  } else if (!all_ok || !temporary) {
    std::fprintf(stderr, "fzm-bench-fleet: scenarios, summaries and logs in %s\n", root.c_str());
  }
  return all_ok ? 0 : 1;
}
