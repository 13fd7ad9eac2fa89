#include "fzm/contract/catalogue.hpp"

#include <sstream>

namespace fzm::contract {

std::vector<TopicSpec> all_topic_specs() {
  std::vector<TopicSpec> specs;
  for (const TopicSpec* spec : topics::kAll) specs.push_back(*spec);
  return specs;
}

int topic_rank(std::string_view name) {
  for (std::size_t i = 0; i < topics::kAll.size(); ++i)
    if (topics::kAll[i]->name == name) return static_cast<int>(i);
  return static_cast<int>(topics::kAll.size());
}

bool keeps_newest_only(std::string_view name) {
  for (const TopicSpec* t : topics::kAll)
    if (t->name == name) return t->qos.depth == 1;
  return false;
}

std::string topics_markdown() {
  std::ostringstream out;
  out << "# Topics\n\n"
      << "Generated from `common/contract/include/fzm/contract/topics.hpp` by `fzm contracts --markdown`;\n"
      << "a unit test keeps this file equal to the catalogue. Types are in `idl/`;\n"
      << "keyed types carry a `@key` id so one topic serves many robots or arms.\n\n"
      << "| topic | type (idl file) | keyed | QoS | rate | publishers | subscribers |\n"
      << "|---|---|---|---|---|---|---|\n";
  for (const auto& s : all_topic_specs()) {
    out << "| `" << s.name << "` | `" << s.type_name << "` (" << s.idl_file << ".idl) | "
        << (s.keyed ? "yes" : "no") << " | " << s.qos.describe() << " | " << s.rate << " | " << s.publishers
        << " | " << s.subscribers << " |\n";
  }
  out << "\nAll participants come from `fzm::dds::Participant`: shared memory plus UDPv4 on\n"
      << "127.0.0.1, builtin transports off, data sharing off. The fzm-logger records every\n"
      << "topic with reliable keep-all readers. The lockstep protocol (fzm/sim/clock's\n"
      << "manifest, fzm/sim/step_ack, the `origin` stamps) is in docs/sim.md, \"Lockstep protocol\".\n";
  return out.str();
}

}  // namespace fzm::contract
