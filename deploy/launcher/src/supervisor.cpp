#include "fzm/launcher/supervisor.hpp"

#include <signal.h>

#include <algorithm>

namespace fzm::launcher {

const char* to_string(ProcState state) {
  switch (state) {
    case ProcState::kPending:
      return "pending";
    case ProcState::kRunning:
      return "running";
    case ProcState::kStopping:
      return "stopping";
    case ProcState::kExited:
      return "exited";
    case ProcState::kFailed:
      return "failed";
    case ProcState::kStopped:
      return "stopped";
  }
  return "?";
}

Supervisor::Supervisor(Deployment deployment, ProcessControl& control, Log log)
    : deployment_(std::move(deployment)), control_(control), log_(std::move(log)) {
  entries_.resize(deployment_.processes.size());
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    entries_[i].status.name = deployment_.processes[i].name;
    entries_[i].status.required = deployment_.processes[i].required;
  }
}

void Supervisor::log(const std::string& line) const {
  if (log_) log_(line);
}

void Supervisor::start(TimePoint now) {
  for (std::size_t i = 0; i < entries_.size() && !stopping_; ++i) launch(i, now);
}

void Supervisor::launch(std::size_t index, TimePoint now) {
  Entry& e = entries_[index];
  const ProcessSpec& spec = deployment_.processes[index];
  e.status.next_start.reset();
  e.status.heartbeat.reset();
  e.killed = false;
  e.hung = false;
  try {
    e.status.pid = control_.start(index, spec);
  } catch (const std::exception& ex) {
    e.status.pid = 0;
    e.status.last_exit.reset();
    failed(index, std::string("could not start: ") + ex.what(), now);
    return;
  }
  e.status.state = ProcState::kRunning;
  e.status.started = now;
  log(spec.name + ": started, pid " + std::to_string(e.status.pid) +
      (e.status.restarts > 0 ? " (restart " + std::to_string(e.status.restarts) + ")" : ""));
}

void Supervisor::on_exit(std::size_t index, const process::ExitStatus& status, TimePoint now) {
  Entry& e = entries_.at(index);
  if (e.status.state != ProcState::kRunning && e.status.state != ProcState::kStopping) return;
  const ProcessSpec& spec = deployment_.processes[index];
  e.status.last_exit = status;
  if (e.status.heartbeat) e.status.heartbeat->lost = true;  // before the lease says so
  if (e.status.state == ProcState::kStopping && !e.hung) {
    e.status.state = ProcState::kStopped;
    log(spec.name + ": stopped (" + status.describe() + (e.killed ? ", after SIGKILL)" : ")"));
    return;
  }
  if (stopping_) {  // ended on its own while the rest is being stopped
    e.status.state = ProcState::kStopped;
    log(spec.name + ": " + status.describe() + " while stopping");
    return;
  }
  if (e.hung) {
    failed(index, "no heartbeat for " + std::to_string(spec.heartbeat_timeout.count()) + " ms", now);
    return;
  }
  if (status.success()) {
    e.status.state = ProcState::kExited;
    log(spec.name + ": exited with code 0");
    if (spec.required) stop_all(now, "required process " + spec.name + " exited");
    return;
  }
  failed(index, status.describe(), now);
}

void Supervisor::failed(std::size_t index, const std::string& why, TimePoint now) {
  Entry& e = entries_[index];
  const ProcessSpec& spec = deployment_.processes[index];
  e.status.last_failure = why;
  const RestartPolicy& policy = spec.restart;
  if (!stopping_ && policy.kind == RestartKind::kOnFailure && e.status.restarts < policy.limit) {
    ++e.status.restarts;
    const auto wait = policy.delay(e.status.restarts);
    e.status.state = ProcState::kPending;
    e.status.next_start = now + wait;
    log(spec.name + ": " + why + "; restart " + std::to_string(e.status.restarts) + " of " +
        std::to_string(policy.limit) + " in " + std::to_string(wait.count()) + " ms");
    return;
  }
  e.status.state = ProcState::kFailed;
  if (policy.kind == RestartKind::kOnFailure) {
    log(spec.name + ": " + why + "; restart limit (" + std::to_string(policy.limit) + ") reached, giving up");
  } else {
    log(spec.name + ": " + why + " (restart policy: never)");
  }
  if (stopping_) return;
  const bool not_started = e.status.pid == 0 && !e.status.last_exit;
  if (spec.required || (deployment_.start_failure_stops && not_started)) {
    outcome_ = kExitRequiredFailed;
    stop_all(now, "required process " + spec.name + " failed");
  } else if (outcome_ == kExitOk) {
    outcome_ = kExitOptionalFailed;
  }
}

void Supervisor::on_heartbeat(const HeartbeatSample& sample, TimePoint now) {
  for (auto& e : entries_) {
    if (e.status.pid == sample.pid &&
        (e.status.state == ProcState::kRunning || e.status.state == ProcState::kStopping)) {
      e.status.heartbeat = HeartbeatSeen{sample, now, false};
      return;
    }
  }
}

void Supervisor::on_heartbeat_lost(pid_t pid, TimePoint /*now*/) {
  for (auto& e : entries_) {
    if (e.status.pid == pid && e.status.heartbeat) e.status.heartbeat->lost = true;
  }
}

void Supervisor::begin_stop(std::size_t index, TimePoint now) {
  Entry& e = entries_[index];
  control_.signal(index, SIGTERM);
  e.status.state = ProcState::kStopping;
  e.kill_at = now + deployment_.processes[index].stop_grace;
  e.killed = false;
}

void Supervisor::stop_all(TimePoint now, std::string_view reason) {
  stopping_ = true;
  log("stopping all: " + std::string(reason));
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    Entry& e = entries_[i];
    if (e.status.state == ProcState::kRunning) {
      begin_stop(i, now);
    } else if (e.status.state == ProcState::kPending) {
      // Never started, or waiting for a restart: it stays down.
      e.status.state =
          e.status.last_exit || !e.status.last_failure.empty() ? ProcState::kFailed : ProcState::kStopped;
      e.status.next_start.reset();
    }
  }
}

void Supervisor::request_stop(TimePoint now, std::string_view reason) {
  if (!stopping_) {
    stop_all(now, reason);
    return;
  }
  log("second stop request (" + std::string(reason) + "): killing what is left");
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    Entry& e = entries_[i];
    if (e.status.state == ProcState::kStopping && !e.killed) {
      control_.signal(i, SIGKILL);
      e.killed = true;
    }
  }
}

void Supervisor::tick(TimePoint now) {
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    Entry& e = entries_[i];
    const ProcessSpec& spec = deployment_.processes[i];
    switch (e.status.state) {
      case ProcState::kPending:
        if (!stopping_ && e.status.next_start && *e.status.next_start <= now) launch(i, now);
        break;
      case ProcState::kStopping:
        if (!e.killed && e.kill_at <= now) {
          log(spec.name + ": still running " + std::to_string(spec.stop_grace.count()) +
              " ms after SIGTERM, sending SIGKILL");
          control_.signal(i, SIGKILL);
          e.killed = true;
        }
        break;
      case ProcState::kRunning:
        if (spec.heartbeat_timeout.count() > 0 && e.status.started) {
          const TimePoint last = e.status.heartbeat ? e.status.heartbeat->received : *e.status.started;
          if (now - last >= spec.heartbeat_timeout) {
            log(spec.name + ": no heartbeat for " + std::to_string(spec.heartbeat_timeout.count()) +
                " ms, stopping it");
            begin_stop(i, now);
            e.hung = true;
          }
        }
        break;
      default:
        break;
    }
  }
}

std::optional<TimePoint> Supervisor::next_deadline() const {
  std::optional<TimePoint> next;
  auto consider = [&next](TimePoint t) {
    if (!next || t < *next) next = t;
  };
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const Entry& e = entries_[i];
    const ProcessSpec& spec = deployment_.processes[i];
    if (e.status.state == ProcState::kPending && e.status.next_start && !stopping_)
      consider(*e.status.next_start);
    if (e.status.state == ProcState::kStopping && !e.killed) consider(e.kill_at);
    if (e.status.state == ProcState::kRunning && spec.heartbeat_timeout.count() > 0 && e.status.started) {
      consider((e.status.heartbeat ? e.status.heartbeat->received : *e.status.started) +
               spec.heartbeat_timeout);
    }
  }
  return next;
}

bool Supervisor::finished() const {
  return std::all_of(entries_.begin(), entries_.end(), [](const Entry& e) {
    switch (e.status.state) {
      case ProcState::kRunning:
      case ProcState::kStopping:
        return false;
      case ProcState::kPending:
        return false;  // stop_all() settles pending entries
      default:
        return true;
    }
  });
}

std::vector<ProcessStatus> Supervisor::status() const {
  std::vector<ProcessStatus> out;
  out.reserve(entries_.size());
  for (const auto& e : entries_) out.push_back(e.status);
  return out;
}

std::vector<std::size_t> Supervisor::live() const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const auto s = entries_[i].status.state;
    if (s == ProcState::kRunning || s == ProcState::kStopping) out.push_back(i);
  }
  return out;
}

}  // namespace fzm::launcher
