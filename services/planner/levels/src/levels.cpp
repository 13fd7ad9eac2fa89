#include "fzm/planner/levels.hpp"

#include <algorithm>

namespace fzm::planner {

std::optional<Levels> levels_named(std::string_view name) {
  if (name == "both") return Levels{true, true};
  if (name == "topological") return Levels{true, false};
  if (name == "geometric") return Levels{false, true};
  return std::nullopt;
}

Levels levels_in(const std::vector<std::string>& args) {
  std::string_view level = "both";
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--level" && i + 1 < args.size()) level = args[i + 1];
    if (args[i].rfind("--level=", 0) == 0) level = std::string_view(args[i]).substr(8);
  }
  return levels_named(level).value_or(Levels{false, false});
}

std::vector<std::string_view> topics_written(Levels levels) {
  auto in = [](const auto& list, const contract::TopicSpec* topic) {
    return std::find(list.begin(), list.end(), topic) != list.end();
  };
  std::vector<std::string_view> out;
  for (const contract::TopicSpec* topic : contract::topics::kAll) {
    if (in(writes::kProcess, topic) || (levels.topological && in(writes::kTopological, topic)) ||
        (levels.geometric && in(writes::kGeometric, topic)))
      out.push_back(topic->name);
  }
  return out;
}

}  // namespace fzm::planner
