#pragma once
// Loading world and scenario files (YAML, docs/sim.md). Everything is checked
// before anything is returned, so nothing half-loads: an unknown key, a
// missing or ill-typed field, a bad value or a dangling reference throws
// LoadError naming the file, the line and the field.

#include <stdexcept>
#include <string>

#include "fzm/config/error.hpp"
#include "fzm/sim/scenario.hpp"
#include "fzm/sim/world.hpp"

namespace fzm::sim {

class LoadError : public config::ConfigError {
 public:
  using ConfigError::ConfigError;
};

World load_world_file(const std::string& path);
// `text` parsed as if it were the file `name` (relative paths resolve from
// `base_dir`).
World load_world_text(const std::string& text, const std::string& name);
Scenario load_scenario_file(const std::string& path);
Scenario load_scenario_text(const std::string& text, const std::string& name, const std::string& base_dir);

}  // namespace fzm::sim
