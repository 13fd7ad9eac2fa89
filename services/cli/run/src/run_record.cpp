#include "fzm/cli/run_record.hpp"

#include <sstream>

#include "fzm/dds/catalogue.hpp"
#include "fzm/planner/levels.hpp"

namespace fzm::cli {

namespace topics = dds::topics;

namespace {

// Whether the catalogue's publishers `column` names process `name`: an entry
// "fzm-<name>", or "fzm-<name> (qualifier)" (a qualifier describes the
// writer, e.g. "scenario goals").
bool column_names(std::string_view column, const std::string& name) {
  const std::string program = "fzm-" + name;
  std::istringstream in{std::string(column)};
  for (std::string entry; std::getline(in, entry, ',');) {
    entry.erase(0, entry.find_first_not_of(' '));
    if (entry == program || (entry.rfind(program + " (", 0) == 0 && entry.back() == ')')) return true;
  }
  return false;
}

}  // namespace

std::vector<std::string> topics_written_by(const sim::ProcessRef& process) {
  std::vector<std::string> out;
  if (process.name == "planner") {
    // Its writers depend on the levels it runs, which it describes itself.
    for (const std::string_view topic : planner::topics_written(planner::levels_in(process.args))) {
      if (topic != topics::kHeartbeat.spec.name) out.emplace_back(topic);
    }
    return out;
  }
  for (const auto& spec : dds::all_topic_specs()) {
    if (spec.name == topics::kHeartbeat.spec.name) continue;
    if (column_names(spec.publishers, process.name)) out.emplace_back(spec.name);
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
