#pragma once
// The error of every project file loader (scenarios, maps, deployments,
// navigator parameters): "file:line: field: message", with the parts kept
// for callers and tests. Each loader derives its own named type from it, so
// a caller can still catch one kind of file's errors alone.

#include <stdexcept>
#include <string>

namespace fzm::config {

class FileError : public std::runtime_error {
 public:
  // `line` is 1-based; 0 when the error is about the file as a whole.
  // `field` may be empty.
  FileError(std::string file, int line, std::string field, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }
  // What is wrong, without the file, line and field.
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
  std::string problem_;
};

// "file:line: field: message" (no ":line" for 0, no "field: " when empty).
std::string describe(const std::string& file, int line, const std::string& field, const std::string& message);

}  // namespace fzm::config
