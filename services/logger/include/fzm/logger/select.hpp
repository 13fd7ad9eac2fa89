#pragma once
// Topic selection by shell-style patterns ("fzm/mobile/*", "*status*").

#include <string>
#include <string_view>
#include <vector>

namespace fzm::logger {

// True when `name` matches one of `include` (all names if it is empty) and
// none of `exclude`. '*' matches any run of characters, '/' included.
bool topic_selected(std::string_view name, const std::vector<std::string>& include,
                    const std::vector<std::string>& exclude);

}  // namespace fzm::logger
