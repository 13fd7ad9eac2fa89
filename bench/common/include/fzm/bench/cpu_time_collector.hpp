#pragma once
// A Google Benchmark reporter that prints as the console one does and keeps
// each benchmark's CPU time per iteration (in the benchmark's unit), so a
// program can print the ratio to its peer measured in the same run.

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

namespace fzm::bench {

class CpuTimeCollector : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Iteration) ns[r.benchmark_name()] = r.GetAdjustedCPUTime();
    }
    ConsoleReporter::ReportRuns(runs);
  }
  // Benchmark name -> CPU time per iteration.
  std::map<std::string, double> ns;
};

/// What a Google Benchmark main does with the registered benchmarks
/// (Initialize, refuse unknown flags, run, Shutdown), keeping each one's CPU
/// time per iteration for the program's ratio table. nullopt: an argument
/// was not understood (already reported); exit with status 1.
inline std::optional<std::map<std::string, double>> run_benchmarks(int& argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return std::nullopt;
  CpuTimeCollector reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return std::move(reporter.ns);
}

}  // namespace fzm::bench
