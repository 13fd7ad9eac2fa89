#include "fzm/planner/csr_graph.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace fzm::planner {

CsrGraph::CsrGraph(VertexId vertex_count, std::span<const WeightedEdge> edges) {
  if (edges.size() >= std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("CsrGraph: too many edges for 32-bit offsets");
  }
  offsets_.assign(static_cast<std::size_t>(vertex_count) + 1, 0);
  for (const WeightedEdge& e : edges) {
    if (e.from >= vertex_count || e.to >= vertex_count) {
      throw std::invalid_argument("CsrGraph: edge " + std::to_string(e.from) + "->" + std::to_string(e.to) +
                                  " has an endpoint outside 0.." + std::to_string(vertex_count) + ")");
    }
    if (!(e.weight >= 0.0) || !std::isfinite(e.weight)) {
      throw std::invalid_argument("CsrGraph: edge " + std::to_string(e.from) + "->" + std::to_string(e.to) +
                                  " has a negative or non-finite weight");
    }
    ++offsets_[e.from + 1];
  }
  for (std::size_t v = 1; v < offsets_.size(); ++v) offsets_[v] += offsets_[v - 1];
  arcs_.resize(edges.size());
  std::vector<std::uint32_t> next(offsets_.begin(), offsets_.end() - 1);
  for (const WeightedEdge& e : edges) arcs_[next[e.from]++] = Arc{e.weight, e.to};
}

}  // namespace fzm::planner
