#pragma once
/// @file
/// Who may publish and subscribe to what under DDS Security: one allow-list
/// per role, structured, derived from the topic catalogue
/// (fzm::contract::all_topic_specs(), whose publishers/subscribers columns
/// are free text). A unit test keeps the two in agreement for every topic,
/// so a topic added without a rule fails it. No DDS.

#include <string>
#include <string_view>
#include <vector>

namespace fzm::security {

struct Role {
  std::string_view name;      // what `fzm security add --role` takes: "navigator"
  std::string_view identity;  // the identity `fzm security init` makes for it (certificate CN)
  std::string_view what;      // the processes that run with it
  std::vector<std::string_view> publishes;
  std::vector<std::string_view> subscribes;
  bool subscribes_all = false;  // every topic of the catalogue (the logger, the tools)
};

// Every role, in a fixed order.
const std::vector<Role>& roles();
// Null when no role has that name.
const Role* find_role(std::string_view name);

// The topics `role` may publish / subscribe to, sorted (subscribes_all
// expanded over the catalogue).
std::vector<std::string> allowed_publish(const Role& role);
std::vector<std::string> allowed_subscribe(const Role& role);

// The roles the catalogue's free text names (a publishers or subscribers
// cell: "fzm-planner (geometric level), fzm-sim (scenario goals)"), sorted
// and unique. Throws std::invalid_argument naming a process the mapping
// does not know, so a new name in the catalogue needs a decision here.
std::vector<std::string> roles_named_by(std::string_view catalogue_text);

// Where the allow-list deliberately differs from the catalogue's text, and why.
struct Deviation {
  std::string_view topic;
  std::string_view role;
  bool publish;  // false: subscribe
  std::string_view reason;
};
const std::vector<Deviation>& deviations();

}  // namespace fzm::security
