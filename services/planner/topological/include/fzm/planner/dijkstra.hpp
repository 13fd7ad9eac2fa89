#pragma once
// Dijkstra's shortest paths over a CsrGraph.
//
// Queue: an indexed 4-ary min-heap with decrease-key whose entries carry
// their key inline (sift compares never chase a pointer). Per-vertex state
// is split by temperature: one dense 32-bit word per vertex says white
// (unreached), black (settled) or the vertex's heap slot, so the test that
// rejects settled neighbours, the most frequent case, reads 4 bytes; dist and
// pred live in their own arrays. Only the vertices a search touched are reset
// before the next one, so a point-to-point query with early exit costs what
// it explores, not O(V). docs/planner.md has the measurements behind these
// choices (a radix heap and lazy heaps were slower here).

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "fzm/planner/csr_graph.hpp"

namespace fzm::planner {

inline constexpr VertexId kNoVertex = std::numeric_limits<VertexId>::max();
inline constexpr double kUnreachable = std::numeric_limits<double>::infinity();

/// A reusable search over one graph (which must outlive it). Not thread-safe:
/// use one Dijkstra per thread.
class Dijkstra {
 public:
  explicit Dijkstra(const CsrGraph& graph);

  /// Full single-source search: afterwards distance(v) is final for every v.
  void run(VertexId source);

  /// Point-to-point: stops as soon as `target` is settled. Returns its
  /// distance, or nullopt when it cannot be reached. Afterwards distance(v)
  /// is final for the settled vertices (those on the target's path included).
  std::optional<double> run(VertexId source, VertexId target);

  /// Distance found by the last run; kUnreachable if v was not reached.
  double distance(VertexId v) const { return state_[v] == kWhite ? kUnreachable : dist_[v]; }
  /// Predecessor on the last run's shortest path; kNoVertex for the source or an unreached v.
  VertexId predecessor(VertexId v) const { return state_[v] == kWhite ? kNoVertex : pred_[v]; }
  /// The path source..v of the last run (empty if v was not reached).
  std::vector<VertexId> path_to(VertexId v) const;

 private:
  struct HeapItem {
    double key;
    VertexId vertex;
  };
  static constexpr std::uint32_t kWhite = std::numeric_limits<std::uint32_t>::max();
  static constexpr std::uint32_t kBlack = kWhite - 1;

  void start(VertexId source);
  template <bool kStopAtTarget>
  bool search(VertexId target);
  void sift_up(std::size_t slot, HeapItem item);
  HeapItem pop_min();

  const CsrGraph& graph_;
  std::vector<double> dist_;
  std::vector<VertexId> pred_;
  std::vector<std::uint32_t> state_;  // kWhite, kBlack, or the vertex's heap slot
  std::vector<VertexId> touched_;     // vertices to reset before the next search
  std::vector<HeapItem> heap_;
};

}  // namespace fzm::planner
