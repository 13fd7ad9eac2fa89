#include "fzm/planner/dijkstra.hpp"

#include <algorithm>
#include <cassert>

namespace fzm::planner {

Dijkstra::Dijkstra(const CsrGraph& graph)
    : graph_(graph), state_(graph.vertex_count(), State{kUnreachable, kNoVertex, 0}) {}

void Dijkstra::start(VertexId source) {
  assert(source < graph_.vertex_count());
  if (++generation_ == 0) {  // the stamp wrapped: forget every old stamp once
    for (State& s : state_) s.stamp = 0;
    generation_ = 1;
  }
  heap_.clear();
  state_[source] = State{0.0, kNoVertex, generation_};
  heap_.push(0.0, source);
}

template <bool kStopAtTarget>
bool Dijkstra::search(VertexId target) {
  const std::uint32_t* offsets = graph_.offsets().data();
  const CsrGraph::Arc* arcs = graph_.arcs().data();
  State* state = state_.data();
  const std::uint32_t gen = generation_;
  while (!heap_.empty()) {
    const auto [d, u] = heap_.pop();
    if (d > state[u].dist) continue;  // stale entry: u was settled with a smaller key
    if constexpr (kStopAtTarget) {
      if (u == target) return true;
    }
    for (std::uint32_t a = offsets[u], end = offsets[u + 1]; a < end; ++a) {
      const CsrGraph::Arc arc = arcs[a];
      const double nd = d + arc.weight;
      State& s = state[arc.to];
      if (s.stamp != gen) {
        s = State{nd, u, gen};
        heap_.push(nd, arc.to);
      } else if (nd < s.dist) {
        s.dist = nd;
        s.pred = u;
        heap_.push(nd, arc.to);
      }
    }
  }
  return false;
}

void Dijkstra::run(VertexId source) {
  start(source);
  search<false>(kNoVertex);
}

std::optional<double> Dijkstra::run(VertexId source, VertexId target) {
  assert(target < graph_.vertex_count());
  start(source);
  if (search<true>(target)) return state_[target].dist;
  return std::nullopt;
}

std::vector<VertexId> Dijkstra::path_to(VertexId v) const {
  std::vector<VertexId> path;
  if (distance(v) == kUnreachable) return path;
  for (VertexId x = v; x != kNoVertex; x = predecessor(x)) path.push_back(x);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace fzm::planner
