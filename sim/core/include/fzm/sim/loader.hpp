#pragma once
// Loading world and scenario files (YAML, docs/sim.md). Everything is checked
// before anything is returned, so nothing half-loads: an unknown key, a
// missing or ill-typed field, a bad value or a dangling reference throws
// LoadError naming the file, the line and the field.

#include <stdexcept>
#include <string>

#include "fzm/sim/scenario.hpp"
#include "fzm/sim/world.hpp"

namespace fzm::sim {

class LoadError : public std::runtime_error {
 public:
  // `line` is 1-based; 0 when the error is about the file as a whole.
  LoadError(std::string file, int line, std::string field, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
};

World load_world_file(const std::string& path);
// `text` parsed as if it were the file `name` (relative paths resolve from
// `base_dir`).
World load_world_text(const std::string& text, const std::string& name);
Scenario load_scenario_file(const std::string& path);
Scenario load_scenario_text(const std::string& text, const std::string& name, const std::string& base_dir);

}  // namespace fzm::sim
