#include "fzm/config/yaml.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace fzm::config {

int line_of(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark m = node.Mark();
  return m.is_null() || m.line < 0 ? 0 : m.line + 1;
}

int column_of(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark m = node.Mark();
  return m.is_null() || m.column < 0 ? 0 : m.column + 1;
}

std::string join(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

std::string item(const std::string& field, std::size_t index) {
  return field + "[" + std::to_string(index) + "]";
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string(), 0, "", "cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ConfigError(path.string(), 0, "", "read error");
  return ss.str();
}

YAML::Node parse(std::string_view text, const std::string& file, const std::string& prefix) {
  return Reader(file).parse(text, prefix);
}

std::filesystem::path resolve(const std::filesystem::path& base, const std::string& path) {
  std::filesystem::path p(path);
  if (p.is_relative()) p = base / p;
  return p.lexically_normal();
}

void Reader::raise_at(int line, int column, const std::string& field, const std::string& problem) const {
  if (raise_ != nullptr) raise_(file_, line, column, field, problem);
  throw ConfigError(file_, line, column, field, problem);
}

void Reader::fail(const YAML::Node& at, const std::string& field, const std::string& problem) const {
  raise_at(line_of(at), marks_ == Marks::lines_and_columns ? column_of(at) : 0, field, problem);
}

YAML::Node Reader::parse(std::string_view text, const std::string& prefix) const {
  try {
    return YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    const bool known = !e.mark.is_null();
    raise_at(known ? e.mark.line + 1 : 0, known && marks_ == Marks::lines_and_columns ? e.mark.column + 1 : 0,
             "", prefix + e.msg);
  }
}

double Reader::number(const YAML::Node& n, const std::string& field) const {
  if (!n.IsScalar()) fail(n, field, "expected a number");
  double v = 0.0;
  if (!YAML::convert<double>::decode(n, v)) fail(n, field, "expected a number, got '" + n.Scalar() + "'");
  if (!std::isfinite(v)) fail(n, field, "expected a finite number, got '" + n.Scalar() + "'");
  return v;
}

std::int64_t Reader::integer(const YAML::Node& n, const std::string& field) const {
  if (!n.IsScalar()) fail(n, field, "expected an integer");
  long long v = 0;
  if (!YAML::convert<long long>::decode(n, v))
    fail(n, field, "expected an integer, got '" + n.Scalar() + "'");
  return v;
}

bool Reader::boolean(const YAML::Node& n, const std::string& field) const {
  if (n.IsScalar() && (n.Scalar() == "true" || n.Scalar() == "false")) return n.Scalar() == "true";
  fail(n, field, "expected true or false");
}

std::string Reader::text(const YAML::Node& n, const std::string& field) const {
  if (!n.IsScalar()) fail(n, field, "expected a string");
  return n.Scalar();
}

std::string Reader::non_empty_text(const YAML::Node& n, const std::string& field) const {
  if (!n.IsScalar() || n.Scalar().empty()) fail(n, field, "expected a non-empty string");
  return n.Scalar();
}

namespace {

template <class Names>
void check_keys_in(const Reader& r, const YAML::Node& map, const std::string& field, const Names& allowed) {
  if (!map.IsMap()) r.fail(map, field, "expected a mapping");
  std::set<std::string> seen;
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    // yaml-cpp keeps one of two equal keys silently; a repeated field is
    // almost always an editing mistake.
    if (!seen.insert(key).second) r.fail(kv.first, join(field, key), "duplicate key");
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      r.fail(kv.first, join(field, key), "unknown key");
    }
  }
}

}  // namespace

void Reader::check_keys(const YAML::Node& map, const std::string& field,
                        std::initializer_list<std::string_view> allowed) const {
  check_keys_in(*this, map, field, allowed);
}

void Reader::check_keys(const YAML::Node& map, const std::string& field,
                        const std::vector<std::string>& allowed) const {
  check_keys_in(*this, map, field, allowed);
}

MapReader::MapReader(const Reader& reader, const YAML::Node& node, std::string path)
    : reader_(reader), node_(node), path_(std::move(path)) {
  if (!node_.IsMap()) fail(node_, path_, "expected a mapping");
}

MapReader::MapReader(const Reader& reader, const YAML::Node& node, std::string path,
                     std::initializer_list<std::string_view> allowed)
    : MapReader(reader, node, std::move(path)) {
  std::set<std::string> seen;
  for (const auto& kv : node_) {
    // A key such as [a] would make Scalar() empty and the message a puzzle.
    if (!kv.first.IsScalar()) fail(kv.first, path_, "expected a name as key");
    const std::string key = kv.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(kv.first, field(key), "unknown key (expected one of: " + list + ")");
    }
    // yaml-cpp keeps one of two equal keys silently.
    if (!seen.insert(key).second) fail(kv.first, field(key), "duplicate key");
  }
}

bool MapReader::has(const std::string& key) {
  used_.insert(key);
  return static_cast<bool>(std::as_const(node_)[key]);
}

YAML::Node MapReader::get(const std::string& key) {
  used_.insert(key);
  const YAML::Node n = std::as_const(node_)[key];
  if (!n) fail(node_, field(key), "missing");
  return n;
}

YAML::Node MapReader::find(const std::string& key) {
  used_.insert(key);
  return std::as_const(node_)[key];
}

YAML::Node MapReader::at(const std::string& key) const {
  const YAML::Node n = std::as_const(node_)[key];
  return n ? n : node_;
}

double MapReader::positive(const std::string& key) {
  const double v = number(key);
  if (!(v > 0.0)) fail(at(key), field(key), "must be > 0");
  return v;
}

double MapReader::positive(const std::string& key, double fallback) {
  const double v = number(key, fallback);
  if (!(v > 0.0)) fail(at(key), field(key), "must be > 0");
  return v;
}

double MapReader::non_negative(const std::string& key) {
  const double v = number(key);
  if (!(v >= 0.0)) fail(at(key), field(key), "must be >= 0");
  return v;
}

double MapReader::non_negative(const std::string& key, double fallback) {
  const double v = number(key, fallback);
  if (!(v >= 0.0)) fail(at(key), field(key), "must be >= 0");
  return v;
}

void MapReader::finish() const {
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (!used_.count(key)) fail(kv.first, field(key), "unknown key");
  }
}

}  // namespace fzm::config
