#pragma once
// Small text helpers shared by the security library's sources (not installed).

#include <string>

namespace fzm::security::detail {

// `s` without leading and trailing blanks (spaces, tabs, line ends).
inline std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

}  // namespace fzm::security::detail
