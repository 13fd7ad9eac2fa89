#pragma once
/// @file
/// Reading YAML project files with errors that name the file, the line and
/// the field ("file:line: field: problem", config::ConfigError). The pieces
/// every loader needs and used to write for itself: the file's text, the
/// parse, the scalar conversions with one wording, and a mapping reader that
/// refuses keys nobody asked for (a typo must not pass silently).
///
/// Flat parameter files are better declared with config::ParamTable
/// (params.hpp), which is built on these; structured files (worlds,
/// scenarios, deployments, maps) walk their tree with MapReader.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <set>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "fzm/config/error.hpp"

namespace fzm::config {

/// 1-based line of a node; 0 when it has none (a node made by the program).
int line_of(const YAML::Node& node);

/// "prefix.key", or "key" when the prefix is empty.
std::string join(const std::string& prefix, const std::string& key);
/// "field[index]".
std::string item(const std::string& field, std::size_t index);

/// The whole file as text; ConfigError(path, 0, "", "cannot open the file"
/// or "read error").
std::string read_text(const std::filesystem::path& path);

/// The YAML document in `text`, named `file` in errors: a syntax error is
/// ConfigError at the parser's line, with no field, "<prefix>" + the parser's
/// message (some loaders say "not valid YAML: ").
YAML::Node parse(std::string_view text, const std::string& file, const std::string& prefix = "");

/// `path` relative to `base` unless absolute, normalised.
std::filesystem::path resolve(const std::filesystem::path& base, const std::string& path);

/// 1-based column of a node; 0 when it has none.
int column_of(const YAML::Node& node);

/// What an error points at: the line (every loader), or the line and the
/// column (the controller files, whose flow-style terms put several fields
/// on one line): "file:line:column: field: problem".
enum class Marks { lines, lines_and_columns };

/// One file being read: fails with its name, and converts scalars with the
/// project's wording. Every conversion refuses what it cannot take whole
/// ("1.5x" is not a number; NaN and infinities are not accepted numbers).
class Reader {
 public:
  /// How a loader raises its own error type (derived from ConfigError);
  /// `column` is 0 unless the reader marks columns.
  using Raise = void (*)(const std::string& file, int line, int column, const std::string& field,
                         const std::string& problem);
  /// Errors are ConfigError, or what `raise` throws (e.g. &raise_as<MapError>).
  explicit Reader(std::string file, Raise raise = nullptr, Marks marks = Marks::lines)
      : file_(std::move(file)), raise_(raise), marks_(marks) {}
  const std::string& file() const noexcept { return file_; }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& field, const std::string& problem) const;

  /// The YAML document in `text` (config::parse), a syntax error raised
  /// as this reader's error type with its marks.
  YAML::Node parse(std::string_view text, const std::string& prefix = "") const;

  /// "expected a number, got 'x'" / "expected a finite number, got '.inf'".
  double number(const YAML::Node& n, const std::string& field) const;
  /// Whole numbers: "expected an integer, got 'x'".
  std::int64_t integer(const YAML::Node& n, const std::string& field) const;
  /// true or false only: "expected true or false".
  bool boolean(const YAML::Node& n, const std::string& field) const;
  /// Any scalar, as written: "expected a string".
  std::string text(const YAML::Node& n, const std::string& field) const;
  /// A non-empty scalar: "expected a non-empty string".
  std::string non_empty_text(const YAML::Node& n, const std::string& field) const;

  /// Fails unless `map` is a mapping ("expected a mapping"), has each key
  /// once ("duplicate key") and only keys of `allowed` ("unknown key").
  void check_keys(const YAML::Node& map, const std::string& field,
                  std::initializer_list<std::string_view> allowed) const;
  /// The same with any container of names.
  void check_keys(const YAML::Node& map, const std::string& field,
                  const std::vector<std::string>& allowed) const;

 private:
  [[noreturn]] void raise_at(int line, int column, const std::string& field,
                             const std::string& problem) const;

  std::string file_;
  Raise raise_ = nullptr;
  Marks marks_ = Marks::lines;
};

/// Reader::Raise for a loader's error type: E(file, line, column, field,
/// problem) when E takes a column, else E(file, line, field, problem).
template <class E>
[[noreturn]] void raise_as(const std::string& file, int line, int column, const std::string& field,
                           const std::string& problem) {
  if constexpr (std::is_constructible_v<E, const std::string&, int, int, const std::string&,
                                        const std::string&>) {
    throw E(file, line, column, field, problem);
  } else {
    throw E(file, line, field, problem);
  }
}

/// read_text, its error rethrown as a loader's own type (file, line, field
/// and problem kept), for loaders whose callers catch that type.
template <class Error>
std::string read_text_as(const std::filesystem::path& path) {
  try {
    return read_text(path);
  } catch (const ConfigError& e) {
    raise_as<Error>(e.file(), e.line(), e.column(), e.field(), e.problem());
  }
}

/// One YAML mapping being read: records the keys asked for, so finish() can
/// refuse the others ("unknown key", at the key's line).
class MapReader {
 public:
  /// Fails unless `node` is a mapping ("expected a mapping"); `path` is the
  /// field name of the mapping itself ("" at the top).
  MapReader(const Reader& reader, const YAML::Node& node, std::string path);
  /// The same, checking the keys at once, before any value is read: a key
  /// that is not a name ("expected a name as key", at this mapping's field),
  /// one not in `allowed` ("unknown key (expected one of: a, b, ...)") or
  /// one given twice ("duplicate key") is refused at its line. A typo is then
  /// reported as itself, not as the required field it was meant to be.
  MapReader(const Reader& reader, const YAML::Node& node, std::string path,
            std::initializer_list<std::string_view> allowed);

  [[noreturn]] void fail(const YAML::Node& at, const std::string& field, const std::string& problem) const {
    reader_.fail(at, field, problem);
  }
  /// The field name of one of this mapping's keys.
  std::string field(const std::string& key) const { return join(path_, key); }
  const std::string& path() const noexcept { return path_; }
  const Reader& reader() const noexcept { return reader_; }
  const std::string& file() const noexcept { return reader_.file(); }
  const YAML::Node& node() const noexcept { return node_; }

  /// Whether `key` is present (and marks it used).
  bool has(const std::string& key);
  /// The value of `key`; "missing" (at this mapping's line) when absent.
  YAML::Node get(const std::string& key);
  /// The value of `key` or an invalid node when absent (marks it used).
  YAML::Node find(const std::string& key);
  /// The node an error about `key` points at: its value, or this mapping.
  YAML::Node at(const std::string& key) const;

  double number(const std::string& key) { return reader_.number(get(key), field(key)); }
  double number(const std::string& key, double fallback) {
    return has(key) ? reader_.number(std::as_const(node_)[key], field(key)) : fallback;
  }
  /// > 0 ("must be > 0"); `fallback` when given and absent.
  double positive(const std::string& key);
  double positive(const std::string& key, double fallback);
  /// >= 0 ("must be >= 0").
  double non_negative(const std::string& key);
  double non_negative(const std::string& key, double fallback);
  std::int64_t integer(const std::string& key) { return reader_.integer(get(key), field(key)); }
  std::int64_t integer(const std::string& key, std::int64_t fallback) {
    return has(key) ? reader_.integer(std::as_const(node_)[key], field(key)) : fallback;
  }
  bool boolean(const std::string& key) { return reader_.boolean(get(key), field(key)); }
  bool boolean(const std::string& key, bool fallback) {
    return has(key) ? reader_.boolean(std::as_const(node_)[key], field(key)) : fallback;
  }
  std::string text(const std::string& key) { return reader_.text(get(key), field(key)); }
  std::string text(const std::string& key, std::string fallback) {
    return has(key) ? reader_.text(std::as_const(node_)[key], field(key)) : std::move(fallback);
  }

  /// Refuses the keys nobody asked for.
  void finish() const;

 private:
  const Reader& reader_;
  YAML::Node node_;
  std::string path_;
  std::set<std::string> used_;
};

}  // namespace fzm::config
