#pragma once
// The topic catalogue as data lives in the contract (fzm/contract/catalogue.hpp,
// no DDS); named here too for DDS code and installed users that include this.

#include "fzm/contract/catalogue.hpp"
#include "fzm/dds/topics.hpp"

namespace fzm::dds {

using contract::all_topic_specs;
using contract::topics_markdown;

}  // namespace fzm::dds
