#pragma once
/// @file
/// The topic catalogue as data: for docs (docs/topics.md is this, verbatim)
/// and tools that list the contract. No DDS.

#include <string>
#include <string_view>
#include <vector>

#include "fzm/contract/topics.hpp"

namespace fzm::contract {

// Every topic's spec, in catalogue order.
std::vector<TopicSpec> all_topic_specs();

// The topic's place in the catalogue (0 first); kAll.size() for a name that
// is not a topic of the contract. The lockstep protocol orders a step's
// inputs by it (docs/sim.md).
int topic_rank(std::string_view name);

// The topic's history keeps one sample per key (KEEP_LAST 1): a reader may
// never see a sample a newer one of the same key replaced. False for a name
// that is not a topic of the contract.
bool keeps_newest_only(std::string_view name);

// The Markdown table of docs/topics.md.
std::string topics_markdown();

}  // namespace fzm::contract
