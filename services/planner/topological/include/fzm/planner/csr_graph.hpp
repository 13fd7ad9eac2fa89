#pragma once
// A directed graph in compressed-sparse-row form: the out-arcs of vertex v
// are arcs()[offsets()[v] .. offsets()[v+1]). Immutable once built.

#include <cstdint>
#include <span>
#include <vector>

namespace fzm::planner {

using VertexId = std::uint32_t;

struct WeightedEdge {
  VertexId from = 0;
  VertexId to = 0;
  double weight = 0.0;
};

class CsrGraph {
 public:
  /// One arc: target and weight side by side, so a relaxation touches one cache line.
  struct Arc {
    double weight;
    VertexId to;
  };

  CsrGraph() = default;

  /// Builds from directed edges (for an undirected graph pass both
  /// directions). Arcs of one vertex keep the input order. Throws
  /// std::invalid_argument on an endpoint >= vertex_count or a weight that
  /// is negative or not finite.
  CsrGraph(VertexId vertex_count, std::span<const WeightedEdge> edges);

  VertexId vertex_count() const { return static_cast<VertexId>(offsets_.empty() ? 0 : offsets_.size() - 1); }
  std::size_t arc_count() const { return arcs_.size(); }
  std::span<const Arc> out_arcs(VertexId v) const {
    return {arcs_.data() + offsets_[v], arcs_.data() + offsets_[v + 1]};
  }
  std::span<const std::uint32_t> offsets() const { return offsets_; }
  std::span<const Arc> arcs() const { return arcs_; }

 private:
  std::vector<std::uint32_t> offsets_;
  std::vector<Arc> arcs_;
};

}  // namespace fzm::planner
