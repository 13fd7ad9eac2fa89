#include "fzm/lockstep/lockstep.hpp"

#include <algorithm>

namespace fzm::lockstep {

std::string describe_missing(const std::vector<Mark>& missing,
                             const std::function<std::size_t(std::string_view topic)>& matched) {
  std::string out;
  for (const Mark& m : missing) {
    if (!out.empty()) out += ", ";
    out += m.topic + " from " + m.writer + " (key '" + m.key + "', seq " + std::to_string(m.seq) +
           "; this reader matches " + std::to_string(matched(m.topic)) + " writer(s))";
  }
  return out;
}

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

void AwaitedStreams::seen(const std::string& key, std::uint64_t step) {
  auto [it, fresh] = newest_.try_emplace(key, step);
  if (!fresh) it->second = std::max(it->second, step);
}

AwaitedStreams::Answer AwaitedStreams::check(std::uint64_t k, Clock::time_point now) {
  Answer answer;
  const auto late = [k](const auto& entry) { return k > 0 && entry.second + 1 < k; };
  if (std::none_of(newest_.begin(), newest_.end(), late)) {
    since_.reset();
    return answer;
  }
  if (!since_) since_ = now;
  if (now - *since_ < patience_) {
    answer.wait = true;
    return answer;
  }
  for (const auto& entry : newest_)
    if (late(entry)) answer.late.push_back(entry.first);
  std::erase_if(newest_, late);
  ++gave_up_;
  since_.reset();
  return answer;
}

std::vector<std::string> AwaitedStreams::awaited() const {
  std::vector<std::string> out;
  out.reserve(newest_.size());
  for (const auto& entry : newest_) out.push_back(entry.first);
  return out;
}

}  // namespace fzm::lockstep
