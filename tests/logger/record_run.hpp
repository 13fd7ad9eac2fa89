#pragma once
// For the logger's tests with real services: a scratch folder, and a
// lockstep run recorded by `fzm run SCENARIO --record DB`.
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fzm/sim/summary.hpp"
#include "fzm/testing/harness.hpp"

namespace fzm::logger::testing {

/// An empty folder of the system's temporary one, named after the test
/// file, the case and this process.
inline std::filesystem::path scratch(const std::string& file, const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() /
             ("fzm-logger-" + file + "-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// `fzm run SCENARIO --record DB --step-limit STEPS --json` on `domain`;
/// fzm-sim's summary (its ground truth). The run must end at the step limit.
inline sim::Summary record_run(int domain, const std::filesystem::path& scenario,
                               const std::filesystem::path& db, std::uint64_t steps) {
  using namespace std::chrono_literals;
  fzm::testing::ProcessGroup procs(domain);
  auto& run =
      procs.start("run",
                  fzm::testing::command_for("fzm", {"run", scenario.string(), "--record", db.string(),
                                                    "--step-limit", std::to_string(steps), "--json",
                                                    "--domain", std::to_string(domain), "--timeout", "120"}),
                  {}, fzm::process::Output::kPipe);
  std::vector<std::string> lines;
  fzm::testing::wait_for_line(run, "never printed", 150s, &lines);
  const auto status = run.wait_for(30s);
  EXPECT_TRUE(status.has_value());
  EXPECT_EQ(status ? status->code : -1, 3) << (status ? status->describe() : "still running");  // step limit
  for (const auto& l : lines) {
    if (!l.empty() && l.front() == '{') return sim::summary_from_json(l);
  }
  ADD_FAILURE() << "fzm run printed no summary";
  return {};
}

}  // namespace fzm::logger::testing
