#include "fzm/security/roles.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>

#include "fzm/contract/catalogue.hpp"
#include "fzm/contract/topics.hpp"

namespace fzm::security {
namespace {

namespace t = contract::topics;

std::vector<Role> make_roles() {
  const std::string_view hb = t::kHeartbeat.name;
  return {
      {"sim",
       "fzm-sim",
       "the world, the sensors, the clock, the lockstep barrier",
       {t::kClock.name, t::kWorld.name, t::kCollision.name, t::kRobotDescription.name, t::kMobileState.name,
        t::kRangeScan.name, t::kLocalGoal.name, t::kArmState.name, t::kLinkProximity.name, t::kArmTarget.name,
        t::kNavRequest.name, t::kSafetyEvent.name, hb},
       {t::kStepAck.name, t::kWorldCommand.name, t::kDriveCommand.name, t::kNavStatus.name,
        t::kJointCommand.name, t::kArmStatus.name, t::kMissionStatus.name, t::kLoggerStatus.name,
        t::kLocalGoal.name, t::kPlan.name, t::kStepStatus.name}},
      {"navigator",
       "fzm-navigator",
       "the navigator, or a replacement navigator",
       {t::kStepAck.name, t::kDriveCommand.name, t::kNavStatus.name, t::kTracks.name, t::kSafetyEvent.name,
        hb},
       {t::kClock.name, t::kRobotDescription.name, t::kMobileState.name, t::kRangeScan.name,
        t::kLocalGoal.name, hb}},
      {"planner",
       "fzm-planner",
       "the planner, both levels or either (--level)",
       {t::kStepAck.name, t::kLocalGoal.name, t::kPlan.name, t::kStepStatus.name, t::kMissionStatus.name,
        t::kTopologicalMap.name, hb},
       {t::kClock.name, t::kWorld.name, t::kMobileState.name, t::kNavStatus.name, t::kTracks.name,
        t::kNavRequest.name, t::kPlan.name, t::kStepStatus.name}},
      {"arm",
       "fzm-arm",
       "the arm controller, or a replacement",
       {t::kJointCommand.name, t::kArmStatus.name, t::kSafetyEvent.name, hb},
       {t::kClock.name, t::kRobotDescription.name, t::kArmState.name, t::kLinkProximity.name,
        t::kArmTarget.name, hb}},
      {"logger",
       "fzm-logger",
       "fzm-logger and fzm record: they record every topic",
       {t::kLoggerStatus.name, hb},
       {},
       true},
      {"foxglove",
       "fzm-foxglove",
       "fzm-foxglove: the live bridge to Foxglove and the browser page; it reads every topic",
       {t::kLoggerStatus.name, hb},
       {},
       true},
      {"mission-watch",
       "fzm-mission-watch",
       "follows a mission, draws its figure",
       {hb},
       {t::kClock.name, t::kWorld.name, t::kRobotDescription.name, t::kMobileState.name, t::kPlan.name,
        t::kMissionStatus.name, t::kTopologicalMap.name}},
      {"tool",
       "fzm-tools",
       "the command line's tools: fzm status, fzm goal, fzm launch, fzm echo, fzm log; scripts and users",
       {t::kNavRequest.name, t::kWorldCommand.name, t::kArmTarget.name, hb},
       {},
       true},
      {"bench",
       "fzm-bench",
       "fzm-bench-latency, both sides",
       {t::kPing.name, t::kPong.name, hb},
       {t::kPing.name, t::kPong.name}},
  };
}

// The catalogue's process names, as its publishers/subscribers cells spell
// them, and the roles they run with.
const std::map<std::string, std::vector<std::string>, std::less<>>& name_to_roles() {
  static const std::map<std::string, std::vector<std::string>, std::less<>> kMap = [] {
    std::map<std::string, std::vector<std::string>, std::less<>> m{
        {"fzm-sim", {"sim"}},
        {"fzm-navigator", {"navigator"}},
        {"fzm-planner", {"planner"}},
        {"fzm-arm", {"arm"}},
        {"fzm-logger", {"logger"}},
        {"fzm record", {"logger"}},  // records like the logger, publishes its status
        {"fzm-foxglove", {"foxglove"}},
        {"figures", {"mission-watch", "tool"}},
        {"fzm goal", {"tool"}},
        {"fzm status", {"tool"}},
        {"fzm launch", {"tool"}},
        {"users", {"tool"}},
        {"tests", {"tool"}},
        {"scenario scripts", {"tool"}},
        {"fzm-planner experiments", {"tool"}},  // experiment scripts, not the fzm-planner process
        {"fzm-bench-latency", {"bench"}},
    };
    std::vector<std::string> every;
    for (const auto& r : roles()) every.emplace_back(r.name);
    m.emplace("every fzm process", every);
    return m;
  }();
  return kMap;
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(' ');
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(' ');
  return std::string(s.substr(b, e - b + 1));
}

std::vector<std::string> sorted(std::set<std::string> s) {
  return {s.begin(), s.end()};
}

}  // namespace

const std::vector<Role>& roles() {
  static const std::vector<Role> kRoles = make_roles();
  return kRoles;
}

const Role* find_role(std::string_view name) {
  for (const auto& r : roles())
    if (r.name == name) return &r;
  return nullptr;
}

std::vector<std::string> allowed_publish(const Role& role) {
  std::set<std::string> out(role.publishes.begin(), role.publishes.end());
  return sorted(std::move(out));
}

std::vector<std::string> allowed_subscribe(const Role& role) {
  std::set<std::string> out(role.subscribes.begin(), role.subscribes.end());
  if (role.subscribes_all)
    for (const auto& spec : contract::all_topic_specs()) out.emplace(spec.name);
  return sorted(std::move(out));
}

std::vector<std::string> roles_named_by(std::string_view text) {
  // Split on commas outside parentheses; a parenthesis is a comment.
  std::vector<std::string> names;
  std::string current;
  int depth = 0;
  for (const char c : text) {
    if (c == '(') ++depth;
    if (depth == 0 && c == ',') {
      names.push_back(trim(current));
      current.clear();
      continue;
    }
    if (depth == 0) current += c;
    if (c == ')') --depth;
  }
  names.push_back(trim(current));
  std::set<std::string> out;
  for (const auto& n : names) {
    if (n.empty()) continue;
    const auto it = name_to_roles().find(n);
    if (it == name_to_roles().end()) {
      throw std::invalid_argument("the catalogue names '" + n +
                                  "', which no security role covers (common/security/src/roles.cpp)");
    }
    out.insert(it->second.begin(), it->second.end());
  }
  return sorted(std::move(out));
}

const std::vector<Deviation>& deviations() {
  static const std::vector<Deviation> kDeviations{
      {t::kLocalGoal.name, "sim", false,
       "fzm-sim holds the hierarchy's outputs for the lockstep barrier (sim/dds/src/endpoints.cpp)"},
      {t::kPlan.name, "sim", false, "lockstep: fzm-sim holds the planner's outputs as inputs of the step"},
      {t::kStepStatus.name, "sim", false,
       "lockstep: fzm-sim holds the planner's outputs as inputs of the step"},
      {t::kHeartbeat.name, "navigator", false,
       "fzm-navigator tells a silent simulator from a quiet one by fzm-sim's heartbeat (docs/sim.md, \"Safe "
       "stop\")"},
      {t::kHeartbeat.name, "arm", false, "fzm-arm, likewise (services/arm/dds/src/node.cpp)"},
      {t::kHeartbeat.name, "navigator", false,
       "fzm-navigator tells a silent simulator by fzm-sim's heartbeat (docs/sim.md, \"Safe stop\")"},
      {t::kHeartbeat.name, "arm", false, "fzm-arm, likewise (services/arm/dds/src/node.cpp)"},
      {t::kClock.name, "mission-watch", false, "fzm-mission-watch draws its figure when the run ends"},
      {t::kMobileState.name, "mission-watch", false, "fzm-mission-watch draws the path driven"},
      {t::kPlan.name, "mission-watch", false, "fzm-mission-watch prints and draws the plan"},
      {t::kMissionStatus.name, "mission-watch", false, "fzm-mission-watch prints the mission's progress"},
  };
  return kDeviations;
}

}  // namespace fzm::security
