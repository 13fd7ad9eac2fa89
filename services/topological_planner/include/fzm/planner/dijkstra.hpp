#pragma once
// Dijkstra's shortest paths over a CsrGraph, with a monotone radix heap
// (radix_heap.hpp) and per-vertex state stamped with a search generation, so
// a point-to-point query costs only what it explores: no O(V) reset.

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "fzm/planner/csr_graph.hpp"
#include "fzm/planner/radix_heap.hpp"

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
  /// distance, or nullopt when it cannot be reached. distance(v) is final
  /// for the vertices settled so far (the target's path included).
  std::optional<double> run(VertexId source, VertexId target);

  /// Distance found by the last run; kUnreachable if v was not reached.
  double distance(VertexId v) const { return state_[v].stamp == generation_ ? state_[v].dist : kUnreachable; }
  /// Predecessor on the shortest path found by the last run; kNoVertex for the source or unreached v.
  VertexId predecessor(VertexId v) const {
    return state_[v].stamp == generation_ ? state_[v].pred : kNoVertex;
  }
  /// The path source..v of the last run (empty if v was not reached).
  std::vector<VertexId> path_to(VertexId v) const;

 private:
  struct State {
    double dist;
    VertexId pred;
    std::uint32_t stamp;  // == generation_ when dist/pred belong to the current search
  };

  void start(VertexId source);
  template <bool kStopAtTarget>
  bool search(VertexId target);

  const CsrGraph& graph_;
  std::vector<State> state_;
  std::uint32_t generation_ = 0;
  RadixHeap<VertexId> heap_;
};

}  // namespace fzm::planner
