#pragma once
/// @file
/// JSON text primitives. The project reads JSON with yaml-cpp (JSON is
/// YAML) and writes its small JSON documents (run summaries, expected files,
/// `fzm log --json`, replay reports) with these, so every writer escapes and
/// rounds the same way.

#include <string>

namespace fzm::config {

/// `s` as a JSON string literal, quotes included: `"` and `\` escaped,
/// \n \r \t by name, other control characters as \u00XX (RFC 8259 §7).
std::string json_string(const std::string& s);

/// `v` as a JSON number with `significant` significant digits (printf %g);
/// `null` for NaN and infinities, which JSON cannot express.
std::string json_number(double v, int significant = 9);

}  // namespace fzm::config
