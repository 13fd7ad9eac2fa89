#include "fzm/config/error.hpp"

#include <utility>

namespace fzm::config {

std::string describe(const std::string& file, int line, int column, const std::string& field,
                     const std::string& problem) {
  std::string out = file;
  if (line > 0) {
    out += ":" + std::to_string(line);
    if (column > 0) out += ":" + std::to_string(column);
  }
  out += ": ";
  if (!field.empty()) out += field + ": ";
  return out + problem;
}

std::string describe(const std::string& file, int line, const std::string& field,
                     const std::string& problem) {
  return describe(file, line, 0, field, problem);
}

ConfigError::ConfigError(std::string file, int line, std::string field, const std::string& problem)
    : ConfigError(std::move(file), line, 0, std::move(field), problem) {}

ConfigError::ConfigError(std::string file, int line, int column, std::string field,
                         const std::string& problem)
    : std::runtime_error(describe(file, line, column, field, problem)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      field_(std::move(field)),
      problem_(problem) {}

ConfigError::ConfigError(const std::string& message) : std::runtime_error(message), problem_(message) {}

}  // namespace fzm::config
