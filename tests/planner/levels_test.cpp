// fzm-planner's description of its levels (fzm_planner_levels, no DDS): the
// levels its --level selects, and the topics each level writes, equal to
// what the topic catalogue's publishers column says of fzm-planner.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "fzm/contract/topics.hpp"
#include "fzm/planner/levels.hpp"

namespace fzm::planner {
namespace {

TEST(PlannerLevels, NamesAndArguments) {
  EXPECT_EQ(levels_named("both"), (Levels{true, true}));
  EXPECT_EQ(levels_named("topological"), (Levels{true, false}));
  EXPECT_EQ(levels_named("geometric"), (Levels{false, true}));
  EXPECT_FALSE(levels_named("Geometric").has_value());
  for (const std::string_view name : kLevelNames) EXPECT_TRUE(levels_named(name).has_value()) << name;

  EXPECT_EQ(levels_in({}), (Levels{true, true}));
  EXPECT_EQ(levels_in({"--map", "m.yaml", "--level", "geometric"}), (Levels{false, true}));
  EXPECT_EQ(levels_in({"--level=topological"}), (Levels{true, false}));
  EXPECT_EQ(levels_in({"--level", "geometric", "--level=topological"}), (Levels{true, false}));  // the last
  EXPECT_EQ(levels_in({"--map", "m.yaml", "--level"}), (Levels{true, true}));  // no value: not a level
  EXPECT_EQ(levels_in({"--level", "upper"}), (Levels{false, false}));          // it would not start
}

TEST(PlannerLevels, TopicsWrittenInCatalogueOrder) {
  EXPECT_EQ(topics_written({false, true}),
            (std::vector<std::string_view>{"fzm/sim/step_ack", "fzm/nav/local_goal",
                                           "fzm/mission/step_status", "fzm/system/heartbeat"}));
  EXPECT_EQ(topics_written({true, false}),
            (std::vector<std::string_view>{"fzm/sim/step_ack", "fzm/mission/plan", "fzm/mission/status",
                                           "fzm/map/topological", "fzm/system/heartbeat"}));
  EXPECT_EQ(topics_written({true, true}).size(), 7u);
  EXPECT_EQ(topics_written({false, false}),
            (std::vector<std::string_view>{"fzm/sim/step_ack", "fzm/system/heartbeat"}));
}

// The entries of a publishers column.
std::vector<std::string> entries(std::string_view column) {
  std::vector<std::string> out;
  std::istringstream in{std::string(column)};
  for (std::string e; std::getline(in, e, ',');) out.push_back(e.substr(e.find_first_not_of(' ')));
  return out;
}

// Each level's list is what the catalogue names "fzm-planner (<level>
// level)"; the process's own, what it names "fzm-planner" (or every process).
TEST(PlannerLevels, EachLevelWritesWhatTheCatalogueSays) {
  auto listed = [](const auto& list, const contract::TopicSpec* t) {
    return std::find(list.begin(), list.end(), t) != list.end();
  };
  for (const contract::TopicSpec* t : contract::topics::kAll) {
    SCOPED_TRACE(std::string(t->name));
    const auto e = entries(t->publishers);
    auto has = [&](const std::string& entry) { return std::find(e.begin(), e.end(), entry) != e.end(); };
    EXPECT_EQ(has("fzm-planner (topological level)"), listed(writes::kTopological, t));
    EXPECT_EQ(has("fzm-planner (geometric level)"), listed(writes::kGeometric, t));
    EXPECT_EQ(has("fzm-planner") || has("every fzm process"), listed(writes::kProcess, t));
    for (const std::string& entry : e) {
      if (entry.rfind("fzm-planner (", 0) == 0) {
        EXPECT_TRUE(entry == "fzm-planner (topological level)" || entry == "fzm-planner (geometric level)")
            << entry << ": a qualifier this description does not know";
      }
    }
  }
}

}  // namespace
}  // namespace fzm::planner
