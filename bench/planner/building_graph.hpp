#pragma once
// Generated topological graphs of grid-like buildings: a W x H grid of
// sectors, each joined to its east and north neighbours by a gateway edge of
// random length, plus shortcuts (long corridors) between sectors up to
// `shortcut_reach` cells apart, costed a little above their straight-line
// length. Seeded: the same arguments give the same graph.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "fzm/planner/csr_graph.hpp"

namespace fzm::bench {

struct BuildingGraph {
  planner::VertexId vertices = 0;
  std::vector<planner::WeightedEdge> edges;  // both directions of every undirected edge
};

inline BuildingGraph make_building_graph(std::uint32_t width, std::uint32_t height, std::uint64_t seed,
                                         double shortcut_fraction = 0.05, int shortcut_reach = 20) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> cell(2.0, 12.0);  // metres between neighbouring sectors' gateways
  std::uniform_real_distribution<double> detour(1.0, 1.3);
  std::uniform_int_distribution<int> offset(-shortcut_reach, shortcut_reach);
  BuildingGraph g;
  g.vertices = width * height;
  auto id = [width](std::uint32_t x, std::uint32_t y) { return y * width + x; };
  auto add = [&g](planner::VertexId a, planner::VertexId b, double w) {
    g.edges.push_back({a, b, w});
    g.edges.push_back({b, a, w});
  };
  g.edges.reserve(static_cast<std::size_t>(g.vertices) * 4 + 8);
  for (std::uint32_t y = 0; y < height; ++y) {
    for (std::uint32_t x = 0; x < width; ++x) {
      if (x + 1 < width) add(id(x, y), id(x + 1, y), cell(rng));
      if (y + 1 < height) add(id(x, y), id(x, y + 1), cell(rng));
    }
  }
  const auto shortcuts = static_cast<std::size_t>(shortcut_fraction * g.vertices);
  std::uniform_int_distribution<std::uint32_t> px(0, width - 1);
  std::uniform_int_distribution<std::uint32_t> py(0, height - 1);
  for (std::size_t i = 0; i < shortcuts; ++i) {
    const std::uint32_t x = px(rng);
    const std::uint32_t y = py(rng);
    const auto x2 =
        static_cast<std::uint32_t>(std::clamp<long>(static_cast<long>(x) + offset(rng), 0, width - 1));
    const auto y2 =
        static_cast<std::uint32_t>(std::clamp<long>(static_cast<long>(y) + offset(rng), 0, height - 1));
    if (x2 == x && y2 == y) continue;
    const double straight = 7.0 * std::hypot(static_cast<double>(x2) - x, static_cast<double>(y2) - y);
    add(id(x, y), id(x2, y2), straight * detour(rng));
  }
  return g;
}

}  // namespace fzm::bench
