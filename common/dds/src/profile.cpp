#include "fzm/dds/profile.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>

namespace fzm::dds {
namespace {

bool name_start(char c) {
  return std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '_';
}
bool name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
}

std::string line_of(std::string_view text, std::size_t at) {
  return "line " +
         std::to_string(1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

}  // namespace

std::string expand_variables(std::string_view text, const Lookup& lookup) {
  std::string out;
  out.reserve(text.size());
  std::size_t i = 0;
  while (i < text.size()) {
    if (text[i] != '$' || i + 1 >= text.size() || text[i + 1] != '{') {
      out += text[i++];
      continue;
    }
    // The matching '}': a fallback may hold ${...} of its own.
    std::size_t close = i + 2;
    for (int depth = 1; close < text.size(); ++close) {
      if (text[close] == '$' && close + 1 < text.size() && text[close + 1] == '{') {
        ++depth;
        ++close;
      } else if (text[close] == '}' && --depth == 0) {
        break;
      }
    }
    if (close >= text.size()) throw ProfileError(line_of(text, i) + ": '${' without its '}'");
    const std::string_view inside = text.substr(i + 2, close - i - 2);
    const std::size_t dash = inside.find(":-");
    const std::string name(inside.substr(0, dash));
    if (name.empty() || !name_start(name[0]) || !std::all_of(name.begin(), name.end(), name_char))
      throw ProfileError(line_of(text, i) + ": '${" + std::string(inside) +
                         "}' is not ${NAME} or ${NAME:-default}");
    const auto value = lookup(name);
    if (value && !value->empty()) {
      out += *value;
    } else if (dash != std::string_view::npos) {
      out += expand_variables(inside.substr(dash + 2), lookup);
    } else {
      throw ProfileError(line_of(text, i) + ": ${" + name + "} is not set (and has no :-default)");
    }
    i = close + 1;
  }
  return out;
}

Lookup environment() {
  return [](const std::string& name) -> std::optional<std::string> {
    const char* v = std::getenv(name.c_str());
    if (v == nullptr) return std::nullopt;
    return std::string(v);
  };
}

}  // namespace fzm::dds
