#include "fzm/planner/dijkstra.hpp"

#include <algorithm>
#include <cassert>

namespace fzm::planner {

namespace {
constexpr std::size_t kArity = 4;
}

Dijkstra::Dijkstra(const CsrGraph& graph)
    : graph_(graph),
      dist_(graph.vertex_count(), kUnreachable),
      pred_(graph.vertex_count(), kNoVertex),
      state_(graph.vertex_count(), kWhite) {}

void Dijkstra::start(VertexId source) {
  assert(source < graph_.vertex_count());
  // Reset only what the last search touched; when that was most of the
  // graph a sequential fill is cheaper than scattered writes.
  if (touched_.size() > state_.size() / 4) {
    std::fill(state_.begin(), state_.end(), kWhite);
  } else {
    for (const VertexId v : touched_) state_[v] = kWhite;
  }
  touched_.clear();
  heap_.clear();
  dist_[source] = 0.0;
  pred_[source] = kNoVertex;
  touched_.push_back(source);
  state_[source] = 0;
  heap_.push_back({0.0, source});
}

void Dijkstra::sift_up(std::size_t slot, HeapItem item) {
  HeapItem* heap = heap_.data();
  std::uint32_t* state = state_.data();
  while (slot > 0) {
    const std::size_t parent = (slot - 1) / kArity;
    if (heap[parent].key <= item.key) break;
    heap[slot] = heap[parent];
    state[heap[slot].vertex] = static_cast<std::uint32_t>(slot);
    slot = parent;
  }
  heap[slot] = item;
  state[item.vertex] = static_cast<std::uint32_t>(slot);
}

Dijkstra::HeapItem Dijkstra::pop_min() {
  const HeapItem top = heap_.front();
  const HeapItem last = heap_.back();
  heap_.pop_back();
  const std::size_t n = heap_.size();
  if (n > 0) {
    HeapItem* heap = heap_.data();
    std::uint32_t* state = state_.data();
    std::size_t slot = 0;
    while (true) {
      const std::size_t first = kArity * slot + 1;
      if (first >= n) break;
      std::size_t best = first;
      double best_key = heap[first].key;
      if (first + kArity <= n) {  // all children present: fixed trip count, unrolled
        for (std::size_t c = first + 1; c < first + kArity; ++c) {
          if (heap[c].key < best_key) {
            best = c;
            best_key = heap[c].key;
          }
        }
      } else {
        for (std::size_t c = first + 1; c < n; ++c) {
          if (heap[c].key < best_key) {
            best = c;
            best_key = heap[c].key;
          }
        }
      }
      if (best_key >= last.key) break;
      heap[slot] = heap[best];
      state[heap[slot].vertex] = static_cast<std::uint32_t>(slot);
      slot = best;
    }
    heap[slot] = last;
    state[last.vertex] = static_cast<std::uint32_t>(slot);
  }
  return top;
}

template <bool kStopAtTarget>
bool Dijkstra::search(VertexId target) {
  const std::uint32_t* offsets = graph_.offsets().data();
  const CsrGraph::Arc* arcs = graph_.arcs().data();
  double* dist = dist_.data();
  VertexId* pred = pred_.data();
  std::uint32_t* state = state_.data();
  while (!heap_.empty()) {
    const HeapItem top = pop_min();
    const VertexId u = top.vertex;
    const double d = top.key;
    state[u] = kBlack;
    if constexpr (kStopAtTarget) {
      if (u == target) return true;
    }
    for (std::uint32_t a = offsets[u], end = offsets[u + 1]; a < end; ++a) {
      const CsrGraph::Arc arc = arcs[a];
      const VertexId v = arc.to;
      const std::uint32_t s = state[v];
      if (s == kBlack) continue;
      const double nd = d + arc.weight;
      if (s == kWhite) {
        dist[v] = nd;
        pred[v] = u;
        touched_.push_back(v);
        heap_.push_back({});
        sift_up(heap_.size() - 1, {nd, v});
      } else if (nd < dist[v]) {
        dist[v] = nd;
        pred[v] = u;
        sift_up(s, {nd, v});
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
  if (search<true>(target)) return dist_[target];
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
