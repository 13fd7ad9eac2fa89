#include "fzm/cli/repeat.hpp"

#include "fzm/config/json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace fzm::cli {

std::vector<HashCount> tally(const std::vector<RunLine>& runs) {
  std::vector<HashCount> out;
  for (const auto& r : runs) {
    if (!r.summary || r.end_reason == "interrupted") continue;
    auto it = std::find_if(out.begin(), out.end(),
                           [&](const HashCount& h) { return h.state_hash == r.state_hash; });
    if (it == out.end()) it = out.insert(out.end(), HashCount{r.state_hash, 0, {}});
    ++it->runs;
    if (std::find(it->steps.begin(), it->steps.end(), r.steps) == it->steps.end()) {
      it->steps.push_back(r.steps);
      std::sort(it->steps.begin(), it->steps.end());
    }
  }
  return out;
}

Verdict verdict(const std::vector<RunLine>& runs, int requested, const std::optional<Expected>& expected) {
  for (const auto& r : runs) {
    if (!r.summary) {
      return {r.status == 0 ? 1 : r.status,
              "run " + std::to_string(r.index) + " of " + std::to_string(requested) + " gave no summary"};
    }
  }
  if (runs.empty()) return {1, "no run"};
  const auto hashes = tally(runs);
  if (hashes.size() > 1) {
    return {kExitHashesDiffer, std::to_string(hashes.size()) + " distinct state hashes in " +
                                   std::to_string(runs.size()) + " runs: the runs are not deterministic"};
  }
  if (static_cast<int>(runs.size()) < requested) {
    // Cut short (interrupted): what ran agreed, but the repetition is not done.
    const auto& last = runs.back();
    return {last.status == 0 ? 1 : last.status, "stopped after run " + std::to_string(last.index) + " of " +
                                                    std::to_string(requested) + " (" + last.end_reason + ")"};
  }
  if (expected) {
    for (const auto& r : runs) {
      if (!compare(*expected, r.end_reason, r.steps, r.state_hash).empty()) {
        return {kExitExpectedMismatch,
                "run " + std::to_string(r.index) + " differs from the expected result"};
      }
    }
    return {0, ""};
  }
  for (const auto& r : runs) {
    if (r.status != 0) {
      return {r.status, "run " + std::to_string(r.index) + " ended with " + r.end_reason + " (status " +
                            std::to_string(r.status) + ")"};
    }
  }
  return {0, ""};
}

bool runs_agree(const std::vector<RunLine>& runs, int requested) {
  return !runs.empty() && static_cast<int>(runs.size()) == requested &&
         std::all_of(runs.begin(), runs.end(), [](const RunLine& r) { return r.summary; }) &&
         tally(runs).size() == 1;
}

std::string format_run_line(const RunLine& r, int requested) {
  char buf[256];
  if (!r.summary) {
    std::snprintf(buf, sizeof buf, "run %3d/%d  no summary (status %d)  %.2f s", r.index, requested, r.status,
                  r.wall_time_s);
  } else {
    std::snprintf(buf, sizeof buf, "run %3d/%d  %-18s %6llu steps  hash %s  %.2f s", r.index, requested,
                  r.end_reason.c_str(), static_cast<unsigned long long>(r.steps), r.state_hash.c_str(),
                  r.wall_time_s);
  }
  return buf;
}

namespace {

std::string steps_text(const std::vector<std::uint64_t>& steps) {
  std::string out;
  for (std::size_t i = 0; i < steps.size(); ++i) out += (i ? ", " : "") + std::to_string(steps[i]);
  return out + (steps.size() == 1 && steps[0] == 1 ? " step" : " steps");
}

}  // namespace

std::string format_tally(const std::vector<HashCount>& hashes, int runs) {
  std::ostringstream o;
  if (hashes.empty()) return "no state hash (no run gave a summary)\n";
  if (hashes.size() == 1) {
    const auto& h = hashes.front();
    o << "1 distinct hash: " << h.state_hash << " (" << h.runs << " of " << runs << " runs, "
      << steps_text(h.steps) << ")\n";
    return o.str();
  }
  o << hashes.size() << " distinct hashes in " << runs << " runs:\n";
  for (const auto& h : hashes) {
    o << "  " << h.state_hash << "  " << h.runs << (h.runs == 1 ? " run,  " : " runs, ")
      << steps_text(h.steps) << "\n";
  }
  return o.str();
}

std::string repeat_json(const std::string& scenario, int requested, const std::vector<RunLine>& runs,
                        const Verdict& v, const std::optional<std::string>& expected_file) {
  std::ostringstream o;
  o << "{\"scenario\":" << config::json_string(scenario) << ",\"repeat\":" << requested << ",\"runs\":[";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    o << (i ? "," : "") << "{\"run\":" << r.index << ",\"exit_status\":" << r.status
      << ",\"summary\":" << (r.summary ? "true" : "false")
      << ",\"end_reason\":" << config::json_string(r.end_reason) << ",\"steps\":" << r.steps
      << ",\"state_hash\":" << config::json_string(r.state_hash)
      << ",\"wall_time_s\":" << config::json_number(r.wall_time_s, 6)
      << ",\"sim_wall_time_s\":" << config::json_number(r.sim_wall_time_s, 6)
      << ",\"logs\":" << config::json_string(r.logs) << "}";
  }
  o << "],\"distinct_hashes\":[";
  const auto hashes = tally(runs);
  for (std::size_t i = 0; i < hashes.size(); ++i) {
    o << (i ? "," : "") << "{\"state_hash\":" << config::json_string(hashes[i].state_hash)
      << ",\"runs\":" << hashes[i].runs << ",\"steps\":[";
    for (std::size_t j = 0; j < hashes[i].steps.size(); ++j) o << (j ? "," : "") << hashes[i].steps[j];
    o << "]}";
  }
  o << "],\"expected_file\":" << (expected_file ? config::json_string(*expected_file) : "null")
    << ",\"exit_status\":" << v.status << ",\"message\":" << config::json_string(v.message) << "}";
  return o.str();
}

}  // namespace fzm::cli
