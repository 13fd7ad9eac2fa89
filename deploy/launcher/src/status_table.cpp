#include "fzm/launcher/status_table.hpp"

#include <algorithm>
#include <cstdio>

namespace fzm::launcher {

std::string format_table(const std::vector<std::string>& header,
                         const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width(header.size(), 0);
  auto measure = [&width](const std::vector<std::string>& row) {
    for (std::size_t c = 0; c < row.size() && c < width.size(); ++c)
      width[c] = std::max(width[c], row[c].size());
  };
  measure(header);
  for (const auto& r : rows) measure(r);
  std::string out;
  auto emit = [&](const std::vector<std::string>& row) {
    std::string line;
    for (std::size_t c = 0; c < width.size(); ++c) {
      const std::string cell = c < row.size() ? row[c] : std::string();
      line += cell;
      if (c + 1 < width.size()) line += std::string(width[c] - cell.size() + 2, ' ');
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  };
  emit(header);
  for (const auto& r : rows) emit(r);
  return out;
}

std::string format_age(Clock::duration age) {
  const double s = std::chrono::duration<double>(age).count();
  char buf[32];
  if (s < 10.0) {
    std::snprintf(buf, sizeof buf, "%.1fs", std::max(0.0, s));
  } else if (s < 60.0) {
    std::snprintf(buf, sizeof buf, "%.0fs", s);
  } else {
    const auto whole = static_cast<long long>(s);
    std::snprintf(buf, sizeof buf, "%lldm%02llds", whole / 60, whole % 60);
  }
  return buf;
}

std::string launch_status_table(const std::vector<ProcessStatus>& processes, TimePoint now) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& p : processes) {
    std::string hb = "-";
    std::string version = "-";
    std::string age = "-";
    if (p.heartbeat) {
      hb = p.heartbeat->lost ? "lost" : p.heartbeat->sample.state;
      version = p.heartbeat->sample.version.empty() ? "-" : p.heartbeat->sample.version;
      age = format_age(now - p.heartbeat->received);
    }
    std::string last = "-";
    if (!p.last_failure.empty()) {
      last = p.last_failure;
    } else if (p.last_exit) {
      last = p.last_exit->describe();
    }
    if (p.state == ProcState::kPending && p.next_start)
      last += " (restart in " + format_age(*p.next_start - now) + ")";
    rows.push_back({p.name + (p.required ? "" : " (optional)"), p.pid > 0 ? std::to_string(p.pid) : "-",
                    to_string(p.state), std::to_string(p.restarts), hb, version, age, last});
  }
  return format_table({"NAME", "PID", "STATE", "RESTARTS", "HEARTBEAT", "VERSION", "AGE", "LAST"}, rows);
}

std::string heartbeat_table(std::vector<HeartbeatSeen> heartbeats, TimePoint now) {
  std::sort(heartbeats.begin(), heartbeats.end(), [](const HeartbeatSeen& a, const HeartbeatSeen& b) {
    return a.sample.name != b.sample.name ? a.sample.name < b.sample.name : a.sample.pid < b.sample.pid;
  });
  std::vector<std::vector<std::string>> rows;
  for (const auto& h : heartbeats) {
    rows.push_back({h.sample.name, std::to_string(h.sample.pid), h.lost ? "lost" : h.sample.state,
                    h.sample.version.empty() ? "-" : h.sample.version, format_age(now - h.received),
                    h.sample.detail});
  }
  return format_table({"NAME", "PID", "STATE", "VERSION", "AGE", "DETAIL"}, rows);
}

}  // namespace fzm::launcher
