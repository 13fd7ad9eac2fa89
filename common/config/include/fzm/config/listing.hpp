#pragma once
/// @file
/// A parameter listing (what a ParamTable declares), without YAML: for
/// --list-params and the docs' tables.

#include <optional>
#include <string>
#include <vector>

namespace fzm::config {

/// One row of a parameter listing: what --list-params prints and the docs show.
struct ParamInfo {
  std::string key;       ///< "escape.plan.window_m"
  std::string unit;      ///< as written in the file ("deg", "m/s"); "" for none
  std::string range;     ///< "> 0", "(0, 360]", "one of: a, b"; "" for any
  std::string fallback;  ///< the default as a file would write it; "required" when there is none
  std::string doc;
};

/// | parameter | unit | range | default | meaning | — one row per parameter, in declaration order.
std::string markdown_table(const std::vector<ParamInfo>& rows);
/// Aligned text, one parameter per line and its meaning below, for --list-params.
std::string help_listing(const std::vector<ParamInfo>& rows);

/// The text of a document between the lines "<!-- generated: NAME -->" and
/// "<!-- end generated: NAME -->" (what a docs test compares with the
/// generated table); nullopt when either marker is missing.
std::optional<std::string> generated_block(const std::string& document, const std::string& name);

}  // namespace fzm::config
