#include "fzm/launcher/runtime.hpp"

#include <poll.h>
#include <pthread.h>
#include <sys/eventfd.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <iostream>
#include <memory>
#include <optional>
#include <system_error>
#include <utility>

#include "fzm/launcher/status_table.hpp"
#include "fzm/process/child.hpp"
#include "fzm/process/line_splitter.hpp"

namespace fzm::launcher {
namespace {

std::system_error os_error(const char* what) {
  return std::system_error(errno, std::generic_category(), what);
}

// Real processes for the Supervisor: one slot per deployment entry, holding
// the current instance and the splitters that prefix its output.
class LocalProcesses : public ProcessControl {
 public:
  struct Slot {
    std::optional<process::Child> child;
    std::unique_ptr<process::LineSplitter> out;
    std::unique_ptr<process::LineSplitter> err;
    bool out_open = false;
    bool err_open = false;
  };

  LocalProcesses(std::size_t count, std::ostream& out, std::ostream& err)
      : slots_(count), out_(out), err_(err) {}

  pid_t start(std::size_t index, const ProcessSpec& spec) override {
    process::Spec s;
    s.argv = spec.argv();
    s.env = spec.environment();
    s.working_dir = spec.working_dir;
    Slot& slot = slots_.at(index);
    slot.child.reset();
    slot.out.reset();
    slot.err.reset();
    slot.out_open = slot.err_open = false;
    if (spec.output != ProcessSpec::Output::kPrefixed) {
      s.output =
          spec.output == ProcessSpec::Output::kFile ? process::Output::kFile : process::Output::kInherit;
      s.output_file = spec.log_file;
      slot.child.emplace(process::Child::spawn(s));
      return slot.child->pid();
    }
    s.output = process::Output::kPipe;
    slot.child.emplace(process::Child::spawn(s));
    const std::string prefix = "[" + spec.name + "] ";
    slot.out = std::make_unique<process::LineSplitter>([this, prefix](std::string_view line) {
      out_ << prefix << line << '\n' << std::flush;
    });
    slot.err = std::make_unique<process::LineSplitter>([this, prefix](std::string_view line) {
      err_ << prefix << line << '\n' << std::flush;
    });
    slot.out_open = slot.err_open = true;
    return slot.child->pid();
  }

  void signal(std::size_t index, int sig) override {
    Slot& slot = slots_.at(index);
    if (slot.child) slot.child->signal_group(sig);
  }

  std::vector<Slot>& slots() { return slots_; }

  // Forwards what the slot's pipes hold now.
  static void read_output(Slot& slot) {
    if (!slot.child) return;
    if (slot.out_open) slot.out_open = slot.out->read_from(slot.child->stdout_fd());
    if (slot.err_open) slot.err_open = slot.err->read_from(slot.child->stderr_fd());
  }

  // The ended instance's last output, then its group killed (whatever it
  // left behind) and its pipes closed.
  static process::ExitStatus retire(Slot& slot, const process::ExitStatus& status) {
    read_output(slot);
    if (slot.out) slot.out->flush();
    if (slot.err) slot.err->flush();
    slot.child->terminate();  // the leader is reaped: SIGKILLs what is left of its group
    slot.child.reset();
    slot.out_open = slot.err_open = false;
    return status;
  }

 private:
  std::vector<Slot> slots_;
  std::ostream& out_;
  std::ostream& err_;
};

std::string signal_name(int sig) {
  const char* abbrev = ::sigabbrev_np(sig);
  return abbrev != nullptr ? std::string("SIG") + abbrev : "signal " + std::to_string(sig);
}

}  // namespace

SignalFd::SignalFd(std::initializer_list<int> signals) {
  sigset_t set;
  sigemptyset(&set);
  for (int s : signals) sigaddset(&set, s);
  if (const int rc = ::pthread_sigmask(SIG_BLOCK, &set, &old_mask_); rc != 0) {
    throw std::system_error(rc, std::generic_category(), "pthread_sigmask");
  }
  fd_ = ::signalfd(-1, &set, SFD_NONBLOCK | SFD_CLOEXEC);
  if (fd_ < 0) throw os_error("signalfd");
}

SignalFd::~SignalFd() {
  drain();
  ::close(fd_);
  ::pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
}

std::vector<int> SignalFd::drain() {
  std::vector<int> out;
  signalfd_siginfo info{};
  for (;;) {
    const ssize_t n = ::read(fd_, &info, sizeof info);
    if (n == static_cast<ssize_t>(sizeof info)) {
      out.push_back(static_cast<int>(info.ssi_signo));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    return out;
  }
}

std::initializer_list<int> launcher_signals() {
  static const std::initializer_list<int> list{SIGINT, SIGTERM, SIGHUP, SIGUSR1, SIGCHLD};
  return list;
}

HeartbeatQueue::HeartbeatQueue() : fd_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
  if (fd_ < 0) throw os_error("eventfd");
}

HeartbeatQueue::~HeartbeatQueue() {
  ::close(fd_);
}

void HeartbeatQueue::push(Event event) {
  {
    std::lock_guard lock(mutex_);
    events_.push_back(std::move(event));
  }
  const std::uint64_t one = 1;
  (void)!::write(fd_, &one, sizeof one);
}

std::vector<HeartbeatQueue::Event> HeartbeatQueue::drain() {
  std::uint64_t count = 0;
  (void)!::read(fd_, &count, sizeof count);
  std::lock_guard lock(mutex_);
  return std::exchange(events_, {});
}

int run_deployment(const Deployment& deployment, SignalFd& signals, const RuntimeOptions& options) {
  std::ostream& out = options.out != nullptr ? *options.out : std::cout;
  std::ostream& err = options.err != nullptr ? *options.err : std::cerr;
  // A closed stdout must not kill the launcher (and with it, its children).
  ::signal(SIGPIPE, SIG_IGN);

  LocalProcesses procs(deployment.processes.size(), out, err);
  Supervisor::Log log;
  if (options.log)
    log = [&err](std::string_view line) { err << "[fzm launch] " << line << '\n' << std::flush; };
  Supervisor supervisor(deployment, procs, log);
  supervisor.start(Clock::now());
  bool deadline_passed = false;

  // What cannot connect, as last logged; checked once a second.
  std::string connection_problems;
  TimePoint next_connection_check = Clock::now();
  const auto names_by_pid = [&supervisor] {
    std::map<int, std::string> names;
    for (const auto& p : supervisor.status())
      if (p.pid > 0) names[static_cast<int>(p.pid)] = p.name;
    return names;
  };

  std::vector<pollfd> fds;
  std::vector<std::pair<std::size_t, bool>> owners;  // for pipe fds: (slot, is_stdout)
  while (!supervisor.finished()) {
    fds.clear();
    owners.clear();
    fds.push_back({signals.fd(), POLLIN, 0});
    if (options.heartbeats != nullptr) fds.push_back({options.heartbeats->wake_fd(), POLLIN, 0});
    const std::size_t first_pipe = fds.size();
    for (std::size_t i = 0; i < procs.slots().size(); ++i) {
      auto& slot = procs.slots()[i];
      if (!slot.child) continue;
      if (slot.out_open) {
        fds.push_back({slot.child->stdout_fd(), POLLIN, 0});
        owners.emplace_back(i, true);
      }
      if (slot.err_open) {
        fds.push_back({slot.child->stderr_fd(), POLLIN, 0});
        owners.emplace_back(i, false);
      }
    }
    // Wake at the supervisor's next deadline, and at least once a second so
    // an exit is noticed even if a SIGCHLD were ever missed.
    int timeout_ms = 1000;
    auto wake_at = [&](TimePoint t) {
      const auto wait = std::chrono::ceil<std::chrono::milliseconds>(t - Clock::now()).count();
      timeout_ms = std::min(timeout_ms, static_cast<int>(std::clamp<long long>(wait, 0, 1000)));
    };
    if (const auto next = supervisor.next_deadline()) wake_at(*next);
    if (options.deadline && !deadline_passed && !supervisor.stopping()) wake_at(*options.deadline);
    if (::poll(fds.data(), fds.size(), timeout_ms) < 0 && errno != EINTR) throw os_error("poll");

    for (const int sig : signals.drain()) {
      const TimePoint now = Clock::now();
      if (sig == SIGUSR1) {
        out << "== fzm launch " << deployment.name << " (" << deployment.file << ") ==\n"
            << launch_status_table(supervisor.status(), now);
        if (options.endpoints) out << "== endpoints ==\n" << options.endpoints(true, names_by_pid());
        out << std::flush;
      } else if (sig != SIGCHLD) {
        supervisor.request_stop(now, "received " + signal_name(sig));
      }
    }
    for (std::size_t k = first_pipe; k < fds.size(); ++k) {
      if ((fds[k].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
      auto& slot = procs.slots()[owners[k - first_pipe].first];
      LocalProcesses::read_output(slot);
    }
    if (options.heartbeats != nullptr) {
      for (const auto& event : options.heartbeats->drain()) {
        if (event.lost) {
          supervisor.on_heartbeat_lost(event.sample.pid, Clock::now());
        } else {
          supervisor.on_heartbeat(event.sample, Clock::now());
        }
      }
    }
    for (std::size_t i = 0; i < procs.slots().size(); ++i) {
      auto& slot = procs.slots()[i];
      if (!slot.child) continue;
      if (const auto status = slot.child->poll()) {
        supervisor.on_exit(i, LocalProcesses::retire(slot, *status), Clock::now());
      }
    }
    // Once the deployment is stopping (fzm-sim ended), the deadline no longer
    // applies: the stop has its own grace periods.
    if (options.deadline && !deadline_passed && !supervisor.stopping() && Clock::now() >= *options.deadline) {
      deadline_passed = true;
      supervisor.request_stop(Clock::now(), "deadline passed");
    }
    if (options.endpoints && options.log && Clock::now() >= next_connection_check) {
      next_connection_check = Clock::now() + std::chrono::seconds(1);
      std::string problems = options.endpoints(false, names_by_pid());
      if (problems != connection_problems) {
        if (problems.empty()) {
          err << "[fzm launch] every endpoint that has a peer matches it now\n" << std::flush;
        } else {
          err << "[fzm launch] endpoints that cannot connect (fzm status --endpoints shows all):\n"
              << problems << std::flush;
        }
        connection_problems = std::move(problems);
      }
    }
    supervisor.tick(Clock::now());
  }
  if (options.report != nullptr) {
    options.report->processes = supervisor.status();
    options.report->deadline_passed = deadline_passed;
  }
  return supervisor.exit_code();
}

}  // namespace fzm::launcher
