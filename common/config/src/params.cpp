#include "fzm/config/params.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace fzm::config {

std::string format_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string format_shown(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::optional<double> unit_limit(std::string_view unit) {
  if (unit == "m") return 10000.0;
  if (unit == "m/s") return 100.0;
  if (unit == "s") return 86400.0;
  if (unit == "deg") return 360.0;
  if (unit == "rad") return 6.3;  // a turn, rounded up
  return std::nullopt;
}

bool Bounds::contains(double v, double (*to_member)(double)) const {
  if (lo && (lo_open ? !(v > to_member(*lo)) : !(v >= to_member(*lo)))) return false;
  if (hi && (hi_open ? !(v < to_member(*hi)) : !(v <= to_member(*hi)))) return false;
  return true;
}

std::string Bounds::text() const {
  if (lo && hi) {
    return std::string(lo_open ? "(" : "[") + format_number(*lo) + ", " + format_number(*hi) +
           (hi_open ? ")" : "]");
  }
  if (lo) return std::string(lo_open ? "> " : ">= ") + format_number(*lo);
  if (hi) return std::string(hi_open ? "< " : "<= ") + format_number(*hi);
  return "";
}

namespace {

// A cell of a Markdown table: pipes escaped, nothing empty.
std::string cell(const std::string& s, bool code = false) {
  if (s.empty()) return "—";
  std::string out;
  for (const char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return code ? "`" + out + "`" : out;
}

}  // namespace

std::string markdown_table(const std::vector<ParamInfo>& rows) {
  std::ostringstream out;
  out << "| parameter | unit | range | default | meaning |\n|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    out << "| " << cell(r.key, true) << " | " << cell(r.unit) << " | " << cell(r.range) << " | "
        << cell(r.fallback) << " | " << cell(r.doc) << " |\n";
  }
  return out.str();
}

std::string help_listing(const std::vector<ParamInfo>& rows) {
  std::size_t width = 0;
  for (const auto& r : rows) width = std::max(width, r.key.size());
  std::ostringstream out;
  for (const auto& r : rows) {
    out << "  " << r.key << std::string(width - r.key.size() + 2, ' ') << "default " << r.fallback;
    if (!r.unit.empty()) out << " " << r.unit;
    if (!r.range.empty()) out << ", " << r.range;
    out << "\n";
    if (!r.doc.empty()) out << "      " << r.doc << "\n";
  }
  return out.str();
}

std::optional<std::string> generated_block(const std::string& document, const std::string& name) {
  const std::string open = "<!-- generated: " + name + " -->\n";
  const std::string close = "<!-- end generated: " + name + " -->";
  const auto begin = document.find(open);
  if (begin == std::string::npos) return std::nullopt;
  const auto from = begin + open.size();
  const auto end = document.find(close, from);
  if (end == std::string::npos) return std::nullopt;
  return document.substr(from, end - from);
}

}  // namespace fzm::config
