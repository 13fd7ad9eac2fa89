#include "fzm/cli/run_record.hpp"

#include <sstream>

#include "fzm/dds/catalogue.hpp"

namespace fzm::cli {

namespace topics = dds::topics;

namespace {

// The levels a process runs, from its `--level` argument: the one option
// that decides which of its writers exist ("both" when absent).
std::string level_of(const std::vector<std::string>& args) {
  std::string level = "both";
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--level" && i + 1 < args.size()) level = args[i + 1];
    if (args[i].rfind("--level=", 0) == 0) level = args[i].substr(8);
  }
  return level;
}

// Whether the catalogue's publishers `column` names `process` running with
// `args`: an entry "fzm-<process>", or "fzm-<process> (qualifier)" whose
// qualifier holds (see run_record.hpp).
bool column_names(std::string_view column, const std::string& process, const std::vector<std::string>& args) {
  const std::string name = "fzm-" + process;
  std::istringstream in{std::string(column)};
  for (std::string entry; std::getline(in, entry, ',');) {
    entry.erase(0, entry.find_first_not_of(' '));
    if (entry == name) return true;
    if (entry.rfind(name + " (", 0) != 0 || entry.back() != ')') continue;
    const std::string qualifier = entry.substr(name.size() + 2, entry.size() - name.size() - 3);
    const std::string suffix = " level";
    if (qualifier.size() <= suffix.size() ||
        qualifier.compare(qualifier.size() - suffix.size(), suffix.size(), suffix) != 0)
      return true;  // descriptive: the writer always exists
    const std::string level = level_of(args);
    if (level == "both" || level == qualifier.substr(0, qualifier.size() - suffix.size())) return true;
  }
  return false;
}

}  // namespace

std::vector<std::string> topics_written_by(const sim::ProcessRef& process) {
  std::vector<std::string> out;
  for (const auto& spec : dds::all_topic_specs()) {
    if (spec.name == topics::kHeartbeat.spec.name) continue;
    if (column_names(spec.publishers, process.name, process.args)) out.emplace_back(spec.name);
  }
  return out;
}

std::map<std::string, int> recorded_writers(const sim::Scenario& scenario,
                                            const std::vector<std::string>& controllers) {
  std::map<std::string, int> out;
  auto add = [&](const sim::ProcessRef& p) {
    for (const auto& t : topics_written_by(p)) ++out[t];
  };
  add({"sim", {}});
  add({"logger", {}});
  if (controllers.empty()) {
    for (const auto& p : scenario.processes) add(p);
  } else {
    if (!scenario.wait_robots.empty()) ++out[std::string(topics::kDriveCommand.spec.name)];
    if (!scenario.wait_arms.empty()) ++out[std::string(topics::kJointCommand.spec.name)];
  }
  return out;
}

int heartbeat_processes(const sim::Scenario& scenario, const std::vector<std::string>& controllers) {
  int n = 2;  // fzm-sim and fzm-logger
  if (controllers.empty()) {
    for (const auto& p : scenario.processes) n += topics_written_by(p).empty() ? 0 : 1;
  }
  return n;
}

}  // namespace fzm::cli
