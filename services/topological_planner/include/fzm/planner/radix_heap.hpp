#pragma once
// A monotone radix heap (Ahuja, Mehlhorn, Orlin & Tarjan 1990) over
// non-negative double keys, for Dijkstra: every pushed key must be >= the
// last popped one, which Dijkstra guarantees for non-negative weights.
//
// Keys are ordered by their IEEE-754 bit patterns (for non-negative doubles
// the unsigned order of the bits is the numeric order). An item lives in
// bucket b = the index of the highest bit in which its key differs from the
// last popped key (0 when equal), so a pop empties bucket 0 or redistributes
// the lowest non-empty bucket into lower ones: each item moves at most 64
// times, in practice a few, and buckets are plain vectors (no sift, no
// position index).

#include <array>
#include <bit>
#include <cassert>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace fzm::planner {

template <class Value>
class RadixHeap {
 public:
  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }

  void clear() {
    for (auto& b : buckets_) b.clear();
    size_ = 0;
    last_ = 0;
  }

  void push(double key, Value value) {
    const std::uint64_t bits = to_bits(key);
    assert(bits >= last_ && "radix heap keys must be monotone");
    buckets_[bucket_of(bits)].push_back({bits, value});
    ++size_;
  }

  /// Removes and returns an item with the smallest key. Precondition: !empty().
  std::pair<double, Value> pop() {
    assert(size_ > 0);
    if (buckets_[0].empty()) refill();
    const Item item = buckets_[0].back();
    buckets_[0].pop_back();
    --size_;
    return {std::bit_cast<double>(item.key), item.value};
  }

 private:
  struct Item {
    std::uint64_t key;
    Value value;
  };
  static constexpr std::size_t kBuckets = 65;

  static std::uint64_t to_bits(double key) {
    assert(key >= 0.0);
    return std::bit_cast<std::uint64_t>(key + 0.0);  // +0.0 turns -0.0 into +0.0
  }
  std::size_t bucket_of(std::uint64_t bits) const {
    return bits == last_ ? 0 : static_cast<std::size_t>(64 - std::countl_zero(bits ^ last_));
  }

  void refill() {
    std::size_t i = 1;
    while (buckets_[i].empty()) ++i;
    std::vector<Item>& from = buckets_[i];
    std::uint64_t min_key = std::numeric_limits<std::uint64_t>::max();
    for (const Item& it : from) min_key = it.key < min_key ? it.key : min_key;
    last_ = min_key;
    for (const Item& it : from) buckets_[bucket_of(it.key)].push_back(it);  // all land below i
    from.clear();
  }

  std::array<std::vector<Item>, kBuckets> buckets_{};
  std::size_t size_ = 0;
  std::uint64_t last_ = 0;
};

}  // namespace fzm::planner
