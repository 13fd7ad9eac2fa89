#pragma once
/// @file
/// The topic catalogue as data: for docs (docs/topics.md is this, verbatim)
/// and tools that list the contract. No DDS.

#include <string>
#include <vector>

#include "fzm/contract/topics.hpp"

namespace fzm::contract {

// Every topic's spec, in catalogue order.
std::vector<TopicSpec> all_topic_specs();

// The Markdown table of docs/topics.md.
std::string topics_markdown();

}  // namespace fzm::contract
