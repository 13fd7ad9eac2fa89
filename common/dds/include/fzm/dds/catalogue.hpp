#pragma once
// The topic catalogue as data: for docs (docs/topics.md is this, verbatim)
// and tools that list the contract.

#include <string>
#include <vector>

#include "fzm/dds/topics.hpp"

namespace fzm::dds {

// Every topic's spec, in catalogue order.
std::vector<TopicSpec> all_topic_specs();

// The Markdown table of docs/topics.md.
std::string topics_markdown();

}  // namespace fzm::dds
