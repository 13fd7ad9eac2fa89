#include "fzm/logger/select.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <charconv>

namespace fzm::logger {

bool topic_selected(std::string_view name, const std::vector<std::string>& include,
                    const std::vector<std::string>& exclude) {
  const std::string n(name);
  const auto match = [&](const std::string& pattern) { return fnmatch(pattern.c_str(), n.c_str(), 0) == 0; };
  if (!include.empty() && std::none_of(include.begin(), include.end(), match)) return false;
  return std::none_of(exclude.begin(), exclude.end(), match);
}

std::vector<AwaitedWriters> parse_awaited_writers(const std::vector<std::string>& entries,
                                                  const std::vector<std::string>& recorded) {
  std::vector<AwaitedWriters> out;
  for (const auto& e : entries) {
    const auto eq = e.rfind('=');
    const std::string topic = e.substr(0, eq);
    std::size_t count = 1;
    if (eq != std::string::npos) {
      const char* first = e.data() + eq + 1;
      const char* last = e.data() + e.size();
      const auto [end, ec] = std::from_chars(first, last, count);
      if (ec != std::errc() || end != last || first == last || count == 0)
        throw std::invalid_argument("--await-writers '" + e +
                                    "': the count after '=' must be a whole number >= 1");
    }
    if (std::find(recorded.begin(), recorded.end(), topic) == recorded.end())
      throw std::invalid_argument("--await-writers '" + e + "': '" + topic + "' is not a recorded topic");
    auto it = std::find_if(out.begin(), out.end(), [&](const AwaitedWriters& a) { return a.topic == topic; });
    if (it == out.end()) {
      out.push_back({topic, count});
    } else {
      it->count = std::max(it->count, count);
    }
  }
  return out;
}

std::string still_awaited(const std::vector<AwaitedWriters>& awaited,
                          const std::vector<std::string>& recorded, const std::vector<std::size_t>& matched) {
  std::string out;
  for (const auto& a : awaited) {
    const auto it = std::find(recorded.begin(), recorded.end(), a.topic);
    const auto i = static_cast<std::size_t>(it - recorded.begin());
    const std::size_t m = i < matched.size() ? matched[i] : 0;
    if (m >= a.count) continue;
    out += (out.empty() ? "" : ", ") + a.topic + " (matched " + std::to_string(m) + " of " +
           std::to_string(a.count) + ")";
  }
  return out;
}

}  // namespace fzm::logger
