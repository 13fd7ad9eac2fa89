// Our Dijkstra against Boost.Graph's (the oracle) on random graphs.
#include "fzm/planner/dijkstra.hpp"

#include <gtest/gtest.h>

#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <cmath>
#include <optional>
#include <random>
#include <set>

namespace fzm::planner {
namespace {

struct EdgeProps {
  double weight;
};
using BoostGraph = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, EdgeProps>;

std::vector<double> boost_distances(VertexId n, const std::vector<WeightedEdge>& edges, VertexId source) {
  std::vector<std::pair<VertexId, VertexId>> pairs;
  std::vector<EdgeProps> props;
  for (const auto& e : edges) {
    pairs.emplace_back(e.from, e.to);
    props.push_back({e.weight});
  }
  const BoostGraph g(boost::edges_are_unsorted_multi_pass, pairs.begin(), pairs.end(), props.begin(), n);
  std::vector<double> dist(n);
  boost::dijkstra_shortest_paths(
      g, source,
      boost::distance_map(boost::make_iterator_property_map(dist.begin(), get(boost::vertex_index, g)))
          .weight_map(get(&EdgeProps::weight, g)));
  return dist;
}

// Random sparse digraph; integer weights make every distance exact, so both
// searches must agree to the bit whatever ties they break differently.
std::vector<WeightedEdge> random_graph(std::mt19937_64& rng, VertexId n, std::size_t m,
                                       bool integer_weights) {
  std::uniform_int_distribution<VertexId> vertex(0, n - 1);
  std::uniform_int_distribution<int> iw(0, 20);
  std::uniform_real_distribution<double> rw(0.0, 10.0);
  std::vector<WeightedEdge> edges;
  for (std::size_t i = 0; i < m; ++i) {
    edges.push_back({vertex(rng), vertex(rng), integer_weights ? static_cast<double>(iw(rng)) : rw(rng)});
  }
  return edges;
}

TEST(PlannerDijkstra, DistancesEqualBoostGraphsOnRandomGraphs) {
  std::mt19937_64 rng(20240607);
  for (int trial = 0; trial < 60; ++trial) {
    const auto n = static_cast<VertexId>(std::uniform_int_distribution<int>(1, 400)(rng));
    const std::size_t m = std::uniform_int_distribution<std::size_t>(0, 6 * n)(rng);
    const bool integer = trial % 2 == 0;
    const auto edges = random_graph(rng, n, m, integer);
    const CsrGraph g(n, edges);
    Dijkstra ours(g);
    for (int q = 0; q < 3; ++q) {
      const VertexId s = std::uniform_int_distribution<VertexId>(0, n - 1)(rng);
      SCOPED_TRACE("trial " + std::to_string(trial) + " n " + std::to_string(n) + " source " +
                   std::to_string(s));
      const auto expected = boost_distances(n, edges, s);
      ours.run(s);
      for (VertexId v = 0; v < n; ++v) {
        // Boost marks unreached vertices with numeric_limits<double>::max().
        const double want = expected[v] == std::numeric_limits<double>::max() ? kUnreachable : expected[v];
        if (integer) {
          ASSERT_EQ(ours.distance(v), want) << "vertex " << v;
        } else if (want == kUnreachable) {
          ASSERT_EQ(ours.distance(v), kUnreachable) << "vertex " << v;
        } else {
          ASSERT_NEAR(ours.distance(v), want, 1e-9 * (1.0 + want)) << "vertex " << v;
        }
      }
      // Point-to-point with early exit gives the same distance, and a path whose arcs add up to it.
      const VertexId t = std::uniform_int_distribution<VertexId>(0, n - 1)(rng);
      const auto d = ours.run(s, t);
      const double want = expected[t] == std::numeric_limits<double>::max() ? kUnreachable : expected[t];
      ASSERT_EQ(d.has_value(), want != kUnreachable);
      if (!d) continue;
      ASSERT_NEAR(*d, want, 1e-9 * (1.0 + want));
      const auto path = ours.path_to(t);
      ASSERT_FALSE(path.empty());
      EXPECT_EQ(path.front(), s);
      EXPECT_EQ(path.back(), t);
      double sum = 0;
      for (std::size_t i = 0; i + 1 < path.size(); ++i) {
        double best = kUnreachable;
        for (const auto& arc : g.out_arcs(path[i])) {
          if (arc.to == path[i + 1]) best = std::min(best, arc.weight);
        }
        ASSERT_NE(best, kUnreachable) << "path uses a missing arc";
        sum += best;
      }
      EXPECT_NEAR(sum, *d, 1e-9 * (1.0 + *d));
    }
  }
}

TEST(PlannerDijkstra, ReusedSearchForgetsThePreviousOne) {
  // 0 -> 1 -> 2, and 3 isolated.
  const std::vector<WeightedEdge> edges{{0, 1, 1.0}, {1, 2, 2.0}};
  const CsrGraph g(4, edges);
  Dijkstra d(g);
  d.run(0);
  EXPECT_EQ(d.distance(2), 3.0);
  EXPECT_EQ(d.run(1, 2), std::optional<double>(2.0));
  EXPECT_EQ(d.distance(0), kUnreachable);
  EXPECT_EQ(d.predecessor(2), 1u);
  EXPECT_EQ(d.predecessor(1), kNoVertex);
  EXPECT_EQ(d.run(0, 3), std::nullopt);
  EXPECT_TRUE(d.path_to(3).empty());
  EXPECT_EQ(d.run(3, 3), std::optional<double>(0.0));
}

TEST(PlannerDijkstra, GraphRejectsBadEdges) {
  const std::vector<WeightedEdge> out_of_range{{0, 5, 1.0}};
  EXPECT_THROW(CsrGraph(2, out_of_range), std::invalid_argument);
  const std::vector<WeightedEdge> negative{{0, 1, -1.0}};
  EXPECT_THROW(CsrGraph(2, negative), std::invalid_argument);
  const std::vector<WeightedEdge> nan{{0, 1, std::nan("")}};
  EXPECT_THROW(CsrGraph(2, nan), std::invalid_argument);
}

}  // namespace
}  // namespace fzm::planner
