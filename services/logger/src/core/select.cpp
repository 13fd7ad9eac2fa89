#include "fzm/logger/select.hpp"

#include <fnmatch.h>

#include <algorithm>

namespace fzm::logger {

bool topic_selected(std::string_view name, const std::vector<std::string>& include,
                    const std::vector<std::string>& exclude) {
  const std::string n(name);
  const auto match = [&](const std::string& pattern) { return fnmatch(pattern.c_str(), n.c_str(), 0) == 0; };
  if (!include.empty() && std::none_of(include.begin(), include.end(), match)) return false;
  return std::none_of(exclude.begin(), exclude.end(), match);
}

}  // namespace fzm::logger
