#include "fzm/lockstep/lockstep.hpp"

#include <algorithm>

namespace fzm::lockstep {

Origin OutputLedger::stamp(std::string_view topic, std::string_view key, std::uint64_t step) {
  auto& seq = newest_[{std::string(topic), std::string(key)}];
  return Origin{writer_, step, ++seq};
}

std::vector<Mark> OutputLedger::marks() const {
  std::vector<Mark> out;
  out.reserve(newest_.size());
  for (const auto& [tk, seq] : newest_) out.push_back(Mark{writer_, tk.first, tk.second, seq});
  return out;
}

Manifest::Manifest(std::vector<std::string> participants, const std::vector<Mark>& marks)
    : participants_(std::move(participants)) {
  merge(marks);
}

void Manifest::merge(const std::vector<Mark>& marks) {
  for (const Mark& m : marks) {
    auto& seq = newest_[{m.writer, m.topic, m.key}];
    seq = std::max(seq, m.seq);
  }
}

std::optional<std::uint64_t> Manifest::seq(std::string_view writer, std::string_view topic,
                                           std::string_view key) const {
  const auto it = newest_.find(std::make_tuple(writer, topic, key));
  if (it == newest_.end()) return std::nullopt;
  return it->second;
}

bool Manifest::gated(std::string_view writer) const {
  if (writer.empty() || !active()) return false;
  if (gate_all_) return true;
  return writer == kSimulator ||
         std::find(participants_.begin(), participants_.end(), writer) != participants_.end();
}

std::vector<Mark> Manifest::marks() const {
  std::vector<Mark> out;
  out.reserve(newest_.size());
  for (const auto& [wtk, seq] : newest_)
    out.push_back(Mark{std::get<0>(wtk), std::get<1>(wtk), std::get<2>(wtk), seq});
  return out;
}

}  // namespace fzm::lockstep
