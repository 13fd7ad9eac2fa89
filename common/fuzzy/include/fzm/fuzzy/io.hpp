#pragma once
/// @file
/// Controller files: the project's YAML format (docs/fuzzy.md) and
/// fuzzylite's FLL language, for the features the engine supports.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "fzm/fuzzy/controller.hpp"
#include "fzm/fuzzy/model.hpp"

namespace fzm::fuzzy {

/// A controller file that cannot be read. what() is "file:line:column: problem"
/// (line and column 1-based; omitted when unknown).
class LoadError : public std::runtime_error {
 public:
  LoadError(std::string file, int line, int column, const std::string& problem);
  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }
  int column() const noexcept { return column_; }
  const std::string& problem() const noexcept { return problem_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string problem_;
};

/// Parses the YAML format; `file` only names the source in errors.
Model parse_yaml(std::string_view text, const std::string& file = "<yaml>");
/// Parses FLL; `file` only names the source in errors.
Model parse_fll(std::string_view text, const std::string& file = "<fll>");

/// Writes FLL that fuzzylite 6 imports with the same outputs. A Mamdani
/// output defuzzified by Eq. (5) is written as a Takagi-Sugeno output of
/// Constant terms (the representative values): fuzzylite's WeightedAverage on
/// membership sets is Tsukamoto inference, not Eq. (5).
std::string to_fll(const Model& model);

/// Reads a file: ".fll" as FLL, anything else as YAML. Throws LoadError.
Model load_model(const std::filesystem::path& path);
/// load_model + compile; model errors are reported as LoadError on the file.
Controller load_controller(const std::filesystem::path& path, CompileOptions options = {});

}  // namespace fzm::fuzzy
