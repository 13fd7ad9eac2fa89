// fzm_contract alone: the catalogue's names and QoS descriptions are usable
// without DDS (this test links neither Fast DDS nor fzm_msgs).
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

#include "fzm/contract/catalogue.hpp"
#include "fzm/contract/topics.hpp"

namespace fzm::contract {
namespace {

TEST(Contract, EveryTopicOnceWithAWellFormedName) {
  std::set<std::string_view> names;
  for (const TopicSpec* t : topics::kAll) {
    SCOPED_TRACE(std::string(t->name));
    EXPECT_TRUE(names.insert(t->name).second) << "duplicate topic name";
    EXPECT_EQ(t->name.rfind("fzm/", 0), 0u);
    EXPECT_EQ(std::count(t->name.begin(), t->name.end(), '/'), 2);
    EXPECT_EQ(t->type_name.rfind("fzm::msg::", 0), 0u);
    EXPECT_FALSE(t->publishers.empty());
    EXPECT_FALSE(t->subscribers.empty());
  }
  EXPECT_EQ(all_topic_specs().size(), topics::kAll.size());
  EXPECT_EQ(all_topic_specs().front().name, topics::kClock.name);
}

TEST(Contract, QosDescriptions) {
  EXPECT_EQ(qos::kLatched.describe(), "reliable, transient-local, keep-last 1");
  EXPECT_EQ(qos::kStream.describe(), "reliable, volatile, keep-last 1, deadline 2000 ms");
  EXPECT_EQ(qos::kHeartbeat.describe(),
            "reliable, volatile, keep-last 1, deadline 1500 ms, liveliness lease 1000 ms");
  EXPECT_EQ((QosSpec{.reliable = false, .depth = 0}).describe(), "best-effort, volatile, keep-all");
}

TEST(Contract, MarkdownListsEveryTopic) {
  const std::string md = topics_markdown();
  for (const TopicSpec* t : topics::kAll) {
    EXPECT_NE(md.find("| `" + std::string(t->name) + "` |"), std::string::npos) << t->name;
  }
}

}  // namespace
}  // namespace fzm::contract
