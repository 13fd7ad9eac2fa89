#pragma once
/// @file
/// Controller files: the project's YAML format (docs/fuzzy.md) and
/// fuzzylite 6's FLL language.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "fzm/config/error.hpp"
#include "fzm/fuzzy/controller.hpp"
#include "fzm/fuzzy/model.hpp"

namespace fzm::fuzzy {

/// A controller file that cannot be read. what() is
/// "file:line:column: field: problem" (line and column 1-based, omitted when
/// unknown; the field is the YAML path, e.g. outputs[0].default, and absent
/// for FLL and for whole-model problems): one of the project's
/// config::ConfigError, with file(), line(), column(), field() and problem().
class LoadError : public config::ConfigError {
 public:
  LoadError(std::string file, int line, int column, const std::string& problem)
      : ConfigError(std::move(file), line, column, "", problem) {}
  LoadError(std::string file, int line, int column, std::string field, const std::string& problem)
      : ConfigError(std::move(file), line, column, std::move(field), problem) {}
};

/// Parses the YAML format; `file` only names the source in errors.
Model parse_yaml(std::string_view text, const std::string& file = "<yaml>");
/// Parses FLL; `file` only names the source in errors.
Model parse_fll(std::string_view text, const std::string& file = "<fll>");

/// One term as an FLL term line's value: "name Type parameters [height]".
std::string to_fll(const Term& term);

/// Writes FLL that fuzzylite 6 imports with the same outputs. A Mamdani
/// output defuzzified by Eq. (5) is written as a Takagi-Sugeno output of
/// Constant terms (the representative values): fuzzylite's WeightedAverage on
/// membership sets is Tsukamoto inference, not Eq. (5).
std::string to_fll(const Model& model);

/// Writes the YAML format, which parse_yaml reads back to the same model
/// (rule tables come back as rule lists). The format has the chapter's
/// features only: a model beyond them (fast_path_eligible() false) throws
/// ModelError; write it with to_fll.
std::string to_yaml(const Model& model);

/// Reads a file: ".fll" as FLL, anything else as YAML. Throws LoadError.
Model load_model(const std::filesystem::path& path);
/// load_model + compile; model errors are reported as LoadError on the file.
Controller load_controller(const std::filesystem::path& path, CompileOptions options = {});

}  // namespace fzm::fuzzy
