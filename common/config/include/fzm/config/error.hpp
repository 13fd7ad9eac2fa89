#pragma once
/// @file
/// The one error of everything that reads a project file or option
/// (parameters, scenarios, maps, deployments, controller files, command-line
/// configuration): "file:line: field: problem", with the parts kept for
/// callers and tests. Each loader derives its own named type from it, so a
/// caller can still catch one kind of file's errors alone, or all of them
/// as config::ConfigError.

#include <stdexcept>
#include <string>

namespace fzm::config {

class ConfigError : public std::runtime_error {
 public:
  /// `line` is 1-based; 0 when the error is about the file as a whole.
  /// `field` may be empty (then "field: " is left out).
  ConfigError(std::string file, int line, std::string field, const std::string& problem);
  /// With a 1-based column (0: unknown): "file:line:column: field: problem".
  /// Only the controller files' messages carry columns.
  ConfigError(std::string file, int line, int column, std::string field, const std::string& problem);
  /// A complete message with no file behind it (a command-line option, a
  /// service's own check): what() is `message`, problem() too.
  explicit ConfigError(const std::string& message);

  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }
  int column() const noexcept { return column_; }
  const std::string& field() const noexcept { return field_; }
  /// What is wrong, without the file, line and field.
  const std::string& problem() const noexcept { return problem_; }

 private:
  std::string file_;
  int line_ = 0;
  int column_ = 0;
  std::string field_;
  std::string problem_;
};

/// "file:line: field: problem" (no ":line" for 0, no "field: " when empty).
std::string describe(const std::string& file, int line, const std::string& field, const std::string& problem);
/// "file:line:column: field: problem" (no ":column" for 0).
std::string describe(const std::string& file, int line, int column, const std::string& field,
                     const std::string& problem);

}  // namespace fzm::config
