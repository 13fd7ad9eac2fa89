// Planning time: fzm's CSR Dijkstra (indexed 4-ary heap, dense vertex state)
// beside Boost.Graph's compressed_sparse_row_graph + dijkstra_shortest_paths,
// on the same generated building graphs (1k, 100k, 1M sectors), in the same
// run; full single-source and point-to-point. Prints ours/Boost ratios.
//
//   fzm-bench-planner [--benchmark_repetitions=5] [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <boost/graph/dijkstra_shortest_paths_no_color_map.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "building_graph.hpp"
#include "fzm/planner/dijkstra.hpp"

namespace {

using fzm::planner::CsrGraph;
using fzm::planner::Dijkstra;
using fzm::planner::VertexId;

struct EdgeProps {
  double weight;
};
using BoostGraph = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, EdgeProps>;
using BoostVertex = boost::graph_traits<BoostGraph>::vertex_descriptor;

struct Size {
  const char* label;
  std::uint32_t width;
  std::uint32_t height;
};
constexpr Size kSizes[] = {{"1k", 32, 32}, {"100k", 317, 316}, {"1M", 1000, 1000}};
constexpr std::size_t kQueries = 64;

// One size's graphs in both representations, the queries, and reusable state.
struct Fixture {
  explicit Fixture(const Size& size) {
    const auto g = fzm::bench::make_building_graph(size.width, size.height, 0xF2A7 + size.width);
    ours = std::make_unique<CsrGraph>(g.vertices, g.edges);
    std::vector<std::pair<BoostVertex, BoostVertex>> pairs;
    std::vector<EdgeProps> props;
    pairs.reserve(g.edges.size());
    props.reserve(g.edges.size());
    for (const auto& e : g.edges) {
      pairs.emplace_back(e.from, e.to);
      props.push_back({e.weight});
    }
    boost_graph = std::make_unique<BoostGraph>(boost::edges_are_unsorted_multi_pass, pairs.begin(),
                                               pairs.end(), props.begin(), g.vertices);
    std::mt19937_64 rng(42 + size.width);
    std::uniform_int_distribution<VertexId> v(0, g.vertices - 1);
    for (std::size_t i = 0; i < kQueries; ++i) queries.emplace_back(v(rng), v(rng));
    search = std::make_unique<Dijkstra>(*ours);
    dist.resize(g.vertices);
    pred.resize(g.vertices);
  }
  std::unique_ptr<CsrGraph> ours;
  std::unique_ptr<BoostGraph> boost_graph;
  std::vector<std::pair<VertexId, VertexId>> queries;
  std::unique_ptr<Dijkstra> search;
  std::vector<double> dist;
  std::vector<BoostVertex> pred;
};

Fixture& fixture(std::size_t i) {
  static std::map<std::size_t, std::unique_ptr<Fixture>> cache;
  auto& f = cache[i];
  if (!f) f = std::make_unique<Fixture>(kSizes[i]);
  return *f;
}

void boost_full(Fixture& f, VertexId s) {
  const BoostGraph& g = *f.boost_graph;
  boost::dijkstra_shortest_paths(
      g, s,
      boost::predecessor_map(boost::make_iterator_property_map(f.pred.begin(), get(boost::vertex_index, g)))
          .distance_map(boost::make_iterator_property_map(f.dist.begin(), get(boost::vertex_index, g)))
          .weight_map(get(&EdgeProps::weight, g)));
}

void boost_full_no_color(Fixture& f, VertexId s) {
  const BoostGraph& g = *f.boost_graph;
  boost::dijkstra_shortest_paths_no_color_map(
      g, s,
      boost::predecessor_map(boost::make_iterator_property_map(f.pred.begin(), get(boost::vertex_index, g)))
          .distance_map(boost::make_iterator_property_map(f.dist.begin(), get(boost::vertex_index, g)))
          .weight_map(get(&EdgeProps::weight, g)));
}

// Boost's way to stop early: a visitor that throws when the target is examined.
struct TargetReached {};
struct StopAtTarget : boost::default_dijkstra_visitor {
  explicit StopAtTarget(BoostVertex t) : target(t) {}
  void examine_vertex(BoostVertex u, const BoostGraph&) const {
    if (u == target) throw TargetReached{};
  }
  BoostVertex target;
};

double boost_p2p(Fixture& f, VertexId s, VertexId t) {
  const BoostGraph& g = *f.boost_graph;
  try {
    boost::dijkstra_shortest_paths(
        g, s,
        boost::predecessor_map(boost::make_iterator_property_map(f.pred.begin(), get(boost::vertex_index, g)))
            .distance_map(boost::make_iterator_property_map(f.dist.begin(), get(boost::vertex_index, g)))
            .weight_map(get(&EdgeProps::weight, g))
            .visitor(StopAtTarget(t)));
  } catch (const TargetReached&) {
  }
  return f.dist[t];
}

bool close(double a, double b) {
  return std::abs(a - b) <= 1e-9 * (1.0 + std::abs(b));
}

// Checks once per size that both searches compute the same distances, so the
// timings compare equal work (and the results are really used).
void verify(std::size_t i) {
  Fixture& f = fixture(i);
  const VertexId s = f.queries[0].first;
  f.search->run(s);
  boost_full(f, s);
  for (VertexId v = 0; v < f.ours->vertex_count(); ++v) {
    if (!close(f.search->distance(v), f.dist[v])) {
      std::fprintf(stderr, "MISMATCH size %s vertex %u: ours %.17g boost %.17g\n", kSizes[i].label, v,
                   f.search->distance(v), f.dist[v]);
      std::exit(1);
    }
  }
  for (const auto& [a, b] : f.queries) {
    const double ours = f.search->run(a, b).value_or(-1.0);
    const double theirs = boost_p2p(f, a, b);
    if (!close(ours, theirs)) {
      std::fprintf(stderr, "MISMATCH size %s query %u->%u: ours %.17g boost %.17g\n", kSizes[i].label, a, b,
                   ours, theirs);
      std::exit(1);
    }
  }
}

volatile double g_sink = 0.0;  // results leave through here, never through DoNotOptimize (TOOLCHAIN.md)

void full_ours(benchmark::State& state, std::size_t i) {
  Fixture& f = fixture(i);
  std::size_t q = 0;
  for (auto _ : state) {
    const VertexId s = f.queries[q++ % kQueries].first;
    f.search->run(s);
    g_sink = f.search->distance(f.ours->vertex_count() - 1);
  }
  state.counters["vertices"] = f.ours->vertex_count();
  state.counters["arcs"] = static_cast<double>(f.ours->arc_count());
}

void full_boost(benchmark::State& state, std::size_t i, bool no_color) {
  Fixture& f = fixture(i);
  std::size_t q = 0;
  for (auto _ : state) {
    const VertexId s = f.queries[q++ % kQueries].first;
    no_color ? boost_full_no_color(f, s) : boost_full(f, s);
    g_sink = f.dist.back();
  }
  state.counters["vertices"] = f.ours->vertex_count();
  state.counters["arcs"] = static_cast<double>(f.ours->arc_count());
}

void p2p_ours(benchmark::State& state, std::size_t i) {
  Fixture& f = fixture(i);
  std::size_t q = 0;
  for (auto _ : state) {
    const auto [s, t] = f.queries[q++ % kQueries];
    g_sink = f.search->run(s, t).value_or(-1.0);
  }
}

void p2p_boost(benchmark::State& state, std::size_t i) {
  Fixture& f = fixture(i);
  std::size_t q = 0;
  for (auto _ : state) {
    const auto [s, t] = f.queries[q++ % kQueries];
    g_sink = boost_p2p(f, s, t);
  }
}

// Console output as usual, plus a table of ours/Boost ratios at the end
// (medians when run with repetitions).
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const bool aggregate = r.run_type == Run::RT_Aggregate;
      if (aggregate && r.aggregate_name != "median") continue;
      const std::string name = r.run_name.function_name;
      if (!aggregate && medians_.count(name) != 0) continue;
      const double to_ms = 1e3 / benchmark::GetTimeUnitMultiplier(r.time_unit);
      if (aggregate) medians_[name] = true;
      real_ms_[name] = r.GetAdjustedRealTime() * to_ms;
      cpu_ms_[name] = r.GetAdjustedCPUTime() * to_ms;
    }
    ConsoleReporter::ReportRuns(runs);
  }

  void print_ratios() const {
    // CPU time is the figure to quote on a shared machine (the searches are
    // single-threaded; real time also counts waiting for a core).
    for (const auto* table : {&cpu_ms_, &real_ms_}) {
      std::printf("\nPlanning time per query, %s time, ms (ratio = ours / peer; target <= 1.0)\n",
                  table == &cpu_ms_ ? "CPU" : "real");
      std::printf("%-6s %-5s %12s %12s %8s %16s %8s\n", "size", "query", "ours", "boost", "ratio",
                  "boost_no_color", "ratio");
      for (const Size& s : kSizes) {
        for (const char* q : {"full", "p2p"}) {
          const auto ours = find(*table, std::string(q) + "/ours/" + s.label);
          const auto boost = find(*table, std::string(q) + "/boost/" + s.label);
          const auto no_color = find(*table, std::string(q) + "/boost_no_color/" + s.label);
          if (!ours || !boost) continue;
          std::printf("%-6s %-5s %12.4f %12.4f %8.3f", s.label, q, *ours, *boost, *ours / *boost);
          if (no_color) std::printf(" %16.4f %8.3f", *no_color, *ours / *no_color);
          std::printf("\n");
        }
      }
    }
  }

 private:
  static std::optional<double> find(const std::map<std::string, double>& table, const std::string& name) {
    const auto it = table.find(name);
    return it == table.end() ? std::nullopt : std::optional<double>(it->second);
  }
  std::map<std::string, double> real_ms_;
  std::map<std::string, double> cpu_ms_;
  std::map<std::string, bool> medians_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  for (std::size_t i = 0; i < std::size(kSizes); ++i) {
    const std::string n = kSizes[i].label;
    const auto unit = i == 0 ? benchmark::kMicrosecond : benchmark::kMillisecond;
    benchmark::RegisterBenchmark(("full/ours/" + n).c_str(), [i](benchmark::State& s) {
      full_ours(s, i);
    })->Unit(unit);
    benchmark::RegisterBenchmark(("full/boost/" + n).c_str(), [i](benchmark::State& s) {
      full_boost(s, i, false);
    })->Unit(unit);
    benchmark::RegisterBenchmark(("full/boost_no_color/" + n).c_str(), [i](benchmark::State& s) {
      full_boost(s, i, true);
    })->Unit(unit);
    benchmark::RegisterBenchmark(("p2p/ours/" + n).c_str(), [i](benchmark::State& s) {
      p2p_ours(s, i);
    })->Unit(unit);
    benchmark::RegisterBenchmark(("p2p/boost/" + n).c_str(), [i](benchmark::State& s) {
      p2p_boost(s, i);
    })->Unit(unit);
  }
  for (std::size_t i = 0; i < std::size(kSizes); ++i) verify(i);
  std::printf("distances checked equal to Boost.Graph's at every size\n");
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_ratios();
  benchmark::Shutdown();
  return 0;
}
