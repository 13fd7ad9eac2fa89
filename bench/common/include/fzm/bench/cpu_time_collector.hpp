#pragma once
// A Google Benchmark reporter that prints as the console one does and keeps
// each benchmark's CPU time per iteration (in the benchmark's unit), so a
// program can print the ratio to its peer measured in the same run.

#include <map>
#include <string>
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

}  // namespace fzm::bench
