#pragma once
// Counters of the DDS status events a writer or reader has seen. Written on
// middleware listener threads, read anywhere: all atomic.

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>

namespace fzm::dds {

struct WriterEvents {
  std::atomic<std::size_t> matched{0};
  std::atomic<std::uint64_t> deadline_missed{0};   // offered deadline missed
  std::atomic<std::uint64_t> liveliness_lost{0};
  std::atomic<std::uint64_t> incompatible_qos{0};
};

struct ReaderEvents {
  std::atomic<std::size_t> matched{0};
  std::atomic<std::uint64_t> deadline_missed{0};   // requested deadline missed
  std::atomic<std::uint64_t> liveliness_lost{0};   // writers that became not alive
  std::atomic<std::int32_t> alive_writers{0};
  std::atomic<std::uint64_t> samples_lost{0};
  std::atomic<std::uint64_t> samples_rejected{0};
  std::atomic<std::uint64_t> incompatible_qos{0};
};

// Optional hooks, called on the listener thread after the counters change.
// Set before creating the endpoint; exceptions are caught and logged.
struct EventHooks {
  std::function<void()> on_deadline_missed;
  std::function<void()> on_liveliness_lost;
  std::function<void(std::uint64_t total_lost)> on_sample_lost;
};

}  // namespace fzm::dds
