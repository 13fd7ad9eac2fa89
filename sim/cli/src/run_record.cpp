#include "fzm/sim/run_record.hpp"

#include "fzm/dds/topics.hpp"

namespace fzm::sim {

namespace topics = dds::topics;

namespace {

std::string planner_level(const std::vector<std::string>& args) {
  std::string level = "both";  // fzm-planner's default
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--level" && i + 1 < args.size()) level = args[i + 1];
    if (args[i].rfind("--level=", 0) == 0) level = args[i].substr(8);
  }
  return level;
}

}  // namespace

std::vector<std::string> topics_written_by(const ProcessRef& process) {
  auto names = [](std::initializer_list<std::string_view> list) {
    return std::vector<std::string>(list.begin(), list.end());
  };
  const auto& n = process.name;
  if (n == "sim") {
    // SimNode's writers, all created whatever the scenario holds.
    return names({topics::kClock.spec.name, topics::kWorld.spec.name, topics::kCollision.spec.name,
                  topics::kRobotDescription.spec.name, topics::kMobileState.spec.name,
                  topics::kRangeScan.spec.name, topics::kArmState.spec.name, topics::kLinkProximity.spec.name,
                  topics::kLocalGoal.spec.name, topics::kArmTarget.spec.name, topics::kNavRequest.spec.name});
  }
  if (n == "navigator") return names({topics::kDriveCommand.spec.name, topics::kNavStatus.spec.name});
  if (n == "arm") return names({topics::kJointCommand.spec.name, topics::kArmStatus.spec.name});
  if (n == "logger") return names({topics::kLoggerStatus.spec.name});
  if (n == "planner") {
    const auto level = planner_level(process.args);
    std::vector<std::string> out;
    if (level == "both" || level == "topological") {
      for (auto t :
           {topics::kPlan.spec.name, topics::kMissionStatus.spec.name, topics::kTopologicalMap.spec.name})
        out.emplace_back(t);
    }
    if (level == "both" || level == "geometric") {
      for (auto t : {topics::kLocalGoal.spec.name, topics::kStepStatus.spec.name}) out.emplace_back(t);
    }
    return out;
  }
  return {};
}

std::map<std::string, int> recorded_writers(const Scenario& scenario,
                                            const std::vector<std::string>& controllers) {
  std::map<std::string, int> out;
  auto add = [&](const ProcessRef& p) {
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

int heartbeat_processes(const Scenario& scenario, const std::vector<std::string>& controllers) {
  int n = 2;  // fzm-sim and fzm-logger
  if (controllers.empty()) {
    for (const auto& p : scenario.processes) n += topics_written_by(p).empty() ? 0 : 1;
  }
  return n;
}

}  // namespace fzm::sim
