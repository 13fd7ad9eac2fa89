#pragma once
// Topic selection by shell-style patterns ("fzm/mobile/*", "*status*"), and
// the writers a recording waits for before it reports ready.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace fzm::logger {

// True when `name` matches one of `include` (all names if it is empty) and
// none of `exclude`. '*' matches any run of characters, '/' included.
bool topic_selected(std::string_view name, const std::vector<std::string>& include,
                    const std::vector<std::string>& exclude);

// `--await-writers TOPIC=N`: the recording is ready once its reader of TOPIC
// has matched at least N writers.
struct AwaitedWriters {
  std::string topic;
  std::size_t count = 1;
};

// Parses "TOPIC=N" (N >= 1) for topics in `recorded`; throws
// std::invalid_argument naming the option and the entry. The same topic twice
// is one entry with the larger count.
std::vector<AwaitedWriters> parse_awaited_writers(const std::vector<std::string>& entries,
                                                  const std::vector<std::string>& recorded);

// What is still awaited, "TOPIC (matched M of N), ..."; empty when every
// count is met. `matched[i]` is the writers matched on `recorded[i]`.
std::string still_awaited(const std::vector<AwaitedWriters>& awaited,
                          const std::vector<std::string>& recorded, const std::vector<std::size_t>& matched);

}  // namespace fzm::logger
