#pragma once
// The launcher's policy, as a state machine with no I/O: it is told what
// happened (a process ended, a heartbeat arrived, a stop was asked, time
// passed) and acts through a ProcessControl. Time is passed in, so tests drive
// it with a fake clock and a fake process factory; the runtime (runtime.hpp)
// drives it with real processes, signals and DDS heartbeats.
//
// Per process: start -> running; when it ends on its own, exit 0 is
// "exited"; a failure (non-zero exit, a signal, a failed start, a heartbeat
// timeout) restarts it under policy on-failure after back-off, up to the
// limit, else it has "failed". When a required process has exited or failed,
// or a stop is requested, every running process gets SIGTERM and, after its
// grace period, SIGKILL. A second stop request kills at once.

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fzm/launcher/deployment.hpp"
#include "fzm/process/child.hpp"

namespace fzm::launcher {

using Clock = std::chrono::steady_clock;
using TimePoint = Clock::time_point;

// The launcher's exit codes (docs/launch.md).
enum ExitCode : int {
  kExitOk = 0,              // stopped on request, or everything ended successfully
  kExitRequiredFailed = 1,  // a required process failed (restarts exhausted): all stopped
  kExitBadDeployment = 2,   // bad deployment file or domain: nothing started
  kExitOptionalFailed = 3,  // ended otherwise normally, but an optional process failed for good
  kExitInternal = 4,        // the launcher itself failed (DDS, poll, fork)
};

// What the launcher does to processes. start() throws std::exception when the
// process cannot be started; signal() goes to the process's whole group.
class ProcessControl {
 public:
  virtual ~ProcessControl() = default;
  virtual pid_t start(std::size_t index, const ProcessSpec& spec) = 0;
  virtual void signal(std::size_t index, int sig) = 0;
};

enum class ProcState {
  kPending,  // not started yet, or waiting for a restart
  kRunning,
  kStopping,  // SIGTERM sent, waiting for it to end
  kExited,    // ended on its own with exit code 0
  kFailed,    // failed and will not be restarted
  kStopped,   // ended after the launcher asked it to stop
};
const char* to_string(ProcState state);

// The last heartbeat a process sent (DDS-free copy of fzm::msg::Heartbeat).
struct HeartbeatSample {
  std::string name;
  pid_t pid = 0;
  std::string version;
  std::string state;  // "starting", "ready", "running", "stopping", "error"
  std::string detail;
  std::uint64_t seq = 0;
};

struct HeartbeatSeen {
  HeartbeatSample sample;
  TimePoint received{};
  bool lost = false;  // its writer lost liveliness (the process died or hangs)
};

struct ProcessStatus {
  std::string name;
  pid_t pid = 0;  // of the current (or last) instance; 0 before the first start
  ProcState state = ProcState::kPending;
  bool required = true;
  int restarts = 0;
  std::optional<process::ExitStatus> last_exit;
  std::string last_failure;  // why it last failed, for the table
  std::optional<HeartbeatSeen> heartbeat;
  std::optional<TimePoint> started;
  std::optional<TimePoint> next_start;  // when pending
};

class Supervisor {
 public:
  using Log = std::function<void(std::string_view)>;

  Supervisor(Deployment deployment, ProcessControl& control, Log log = {});

  // Starts every process, in file order.
  void start(TimePoint now);
  // The current instance of process `index` ended.
  void on_exit(std::size_t index, const process::ExitStatus& status, TimePoint now);
  // A heartbeat arrived; matched to a process by pid (others are ignored).
  void on_heartbeat(const HeartbeatSample& sample, TimePoint now);
  // The heartbeat writer of process `pid` lost liveliness.
  void on_heartbeat_lost(pid_t pid, TimePoint now);
  // Stops everything (Ctrl-C, SIGTERM). A second request kills at once.
  void request_stop(TimePoint now, std::string_view reason);
  // Starts due restarts, escalates SIGTERM to SIGKILL, checks heartbeat timeouts.
  void tick(TimePoint now);

  // The next time tick() has something to do.
  std::optional<TimePoint> next_deadline() const;
  // Nothing runs and nothing will be started again.
  bool finished() const;
  bool stopping() const { return stopping_; }
  int exit_code() const { return outcome_; }
  const Deployment& deployment() const { return deployment_; }
  std::vector<ProcessStatus> status() const;
  // The indices of processes that currently run (or are being stopped).
  std::vector<std::size_t> live() const;

 private:
  struct Entry {
    ProcessStatus status;
    TimePoint kill_at{};
    bool killed = false;
    bool hung = false;  // stopped because of a heartbeat timeout: counts as a failure
  };

  void launch(std::size_t index, TimePoint now);
  void failed(std::size_t index, const std::string& why, TimePoint now);
  void begin_stop(std::size_t index, TimePoint now);
  void stop_all(TimePoint now, std::string_view reason);
  void log(const std::string& line) const;

  Deployment deployment_;
  ProcessControl& control_;
  Log log_;
  std::vector<Entry> entries_;
  bool stopping_ = false;
  int outcome_ = kExitOk;
};

}  // namespace fzm::launcher
