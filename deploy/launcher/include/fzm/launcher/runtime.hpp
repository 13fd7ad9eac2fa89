#pragma once
// The launcher's single-threaded poll loop: real processes (fzm::process::
// Child, each in its own process group, output through pipes), signals
// through a signalfd (no work in signal handlers), heartbeats from a
// HeartbeatSource that may be fed from another thread (the DDS edge in
// fzm_launch_cli), and the Supervisor's policy.

#include <signal.h>
#include <sys/types.h>

#include <functional>
#include <initializer_list>
#include <map>
#include <mutex>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "fzm/launcher/deployment.hpp"
#include "fzm/launcher/supervisor.hpp"

namespace fzm::launcher {

// Blocks `signals` in the calling thread and reads them from a signalfd.
// Construct it before any thread exists (threads inherit the mask, and a
// signal must be blocked in every thread for the signalfd to see it).
class SignalFd {
 public:
  explicit SignalFd(std::initializer_list<int> signals);
  ~SignalFd();
  SignalFd(const SignalFd&) = delete;
  SignalFd& operator=(const SignalFd&) = delete;

  int fd() const { return fd_; }
  // The signals waiting, in arrival order (never blocks).
  std::vector<int> drain();

 private:
  int fd_ = -1;
  sigset_t old_mask_{};
};

// The launcher's signals: SIGINT, SIGTERM, SIGHUP (stop), SIGUSR1 (status
// table), SIGCHLD (a child ended).
std::initializer_list<int> launcher_signals();

// Heartbeat events handed over from another thread. push() may be called from
// any thread; drain() and wake_fd() belong to the poll loop.
class HeartbeatQueue {
 public:
  struct Event {
    HeartbeatSample sample;  // for a lost event only sample.pid is meaningful
    bool lost = false;
  };
  HeartbeatQueue();
  ~HeartbeatQueue();
  HeartbeatQueue(const HeartbeatQueue&) = delete;
  HeartbeatQueue& operator=(const HeartbeatQueue&) = delete;

  void push(Event event);
  int wake_fd() const { return fd_; }
  std::vector<Event> drain();

 private:
  int fd_ = -1;       // eventfd: readable while events wait
  std::mutex mutex_;  // guards events_
  std::vector<Event> events_;
};

// How a deployment ended, for a caller that reports on it itself (`fzm run`
// prints which of its processes failed, with their log files).
struct RunReport {
  std::vector<ProcessStatus> processes;  // the Supervisor's last view, in deployment order
  bool deadline_passed = false;          // stopped because RuntimeOptions::deadline came
};

struct RuntimeOptions {
  std::ostream* out = nullptr;           // children's stdout and the status table; default std::cout
  std::ostream* err = nullptr;           // children's stderr and the launcher's messages; default std::cerr
  HeartbeatQueue* heartbeats = nullptr;  // optional
  // The launcher's own lines ("[fzm launch] nav: started, pid 12"); false
  // keeps them off `err` (`fzm run` reports in its own words).
  bool log = true;
  // When set and nothing is being stopped yet, everything is stopped at this
  // time (as on SIGTERM) and the report says so: `fzm run --timeout`.
  std::optional<TimePoint> deadline;
  RunReport* report = nullptr;  // filled before run_deployment returns, if given
  // The domain's endpoints as text (fzm/dds/endpoint_graph.hpp), the
  // processes named by pid: every endpoint (`all`), else only those that
  // cannot connect ("" when none). Optional; the launcher logs the second
  // whenever it changes and prints the first after SIGUSR1's table.
  std::function<std::string(bool all, const std::map<int, std::string>& names)> endpoints;
};

// Runs the deployment until it is finished; returns the launcher's exit code
// (ExitCode). Every child is reaped, and its group killed, before it returns.
int run_deployment(const Deployment& deployment, SignalFd& signals, const RuntimeOptions& options);

}  // namespace fzm::launcher
