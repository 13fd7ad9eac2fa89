#include "fzm/config/file_error.hpp"

#include <utility>

namespace fzm::config {

std::string describe(const std::string& file, int line, const std::string& field,
                     const std::string& message) {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line);
  out += ": ";
  if (!field.empty()) out += field + ": ";
  return out + message;
}

FileError::FileError(std::string file, int line, std::string field, const std::string& message)
    : std::runtime_error(describe(file, line, field, message)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      problem_(message) {}

}  // namespace fzm::config
