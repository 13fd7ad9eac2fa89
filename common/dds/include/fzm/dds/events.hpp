#pragma once
// Counters of the DDS status events a writer or reader has seen. Written on
// middleware listener threads, read anywhere: all atomic, or guarded and
// said so.

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <set>

namespace fzm::dds {

// A 16-byte RTPS GUID: 12-byte participant prefix, then the entity id.
using Guid = std::array<std::uint8_t, 16>;
using GuidPrefix = std::array<std::uint8_t, 12>;

// The remote endpoints matched now, kept from the matched-status events (Fast
// DDS 2.9 does not implement get_matched_subscriptions). Guarded by `mutex_`.
class MatchedPeers {
 public:
  void update(const Guid& peer, int change) {
    std::lock_guard lock(mutex_);
    if (change > 0) peers_.insert(peer);
    if (change < 0) peers_.erase(peer);
  }
  // True when an endpoint of the participant with this prefix is matched.
  bool any_of_participant(const GuidPrefix& prefix) const {
    std::lock_guard lock(mutex_);
    Guid low{};
    std::copy(prefix.begin(), prefix.end(), low.begin());
    const auto it = peers_.lower_bound(low);
    return it != peers_.end() && std::equal(prefix.begin(), prefix.end(), it->begin());
  }

 private:
  mutable std::mutex mutex_;
  std::set<Guid> peers_;
};

struct WriterEvents {
  std::atomic<std::size_t> matched{0};
  MatchedPeers readers;                           // the readers matched now, by GUID
  std::atomic<std::uint64_t> deadline_missed{0};  // offered deadline missed
  std::atomic<std::uint64_t> liveliness_lost{0};
  std::atomic<std::uint64_t> incompatible_qos{0};
  std::atomic<std::uint32_t> last_incompatible_policy{0};  // a QosPolicyId_t; 0: none
};

struct ReaderEvents {
  std::atomic<std::size_t> matched{0};
  std::atomic<std::uint64_t> deadline_missed{0};  // requested deadline missed
  std::atomic<std::uint64_t> liveliness_lost{0};  // writers that became not alive
  std::atomic<std::int32_t> alive_writers{0};
  std::atomic<std::uint64_t> samples_lost{0};
  std::atomic<std::uint64_t> samples_rejected{0};
  // Of those, the samples of a key beyond max_instances: Fast DDS 2.9
  // acknowledges them to the writer and drops them, so unlike a sample
  // refused for a full history (it is sent again) they are lost for good.
  std::atomic<std::uint64_t> instance_limit_drops{0};
  std::atomic<std::uint64_t> incompatible_qos{0};
  std::atomic<std::uint32_t> last_incompatible_policy{0};  // a QosPolicyId_t; 0: none
};

// Optional hooks, called on the listener thread after the counters change.
// Set before creating the endpoint; exceptions are caught and logged.
struct EventHooks {
  std::function<void()> on_deadline_missed;
  std::function<void()> on_liveliness_lost;
  std::function<void(std::uint64_t total_lost)> on_sample_lost;
  std::function<void(std::uint64_t total_dropped)>
      on_instance_limit_drop;  // ReaderEvents::instance_limit_drops
};

}  // namespace fzm::dds
