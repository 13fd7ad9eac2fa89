// `fzm run` of a Robuter scenario with the Cyclone DDS navigator in place of
// fzm-navigator (FZM_NAVIGATOR_BIN): the goal met, no collision. fzm run
// leases its own DDS domain.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "fzm/process/child.hpp"
#include "fzm/sim/summary.hpp"

namespace {

namespace fs = std::filesystem;

TEST(CycloneNavigator, RunsARobuterScenarioToItsGoal) {
  const fs::path bin = fs::path(FZM_BINARY_DIR) / "bin";
  const auto out_file = fs::temp_directory_path() / ("fzm-cyclone-run-" + std::to_string(::getpid()) + ".out");
  fzm::process::Spec spec;
  spec.argv = {(bin / "fzm").string(),
               "run",
               (fs::path(FZM_SOURCE_DIR) / "scenarios/robuter/local_a.yaml").string(),
               "--json",
               "--timeout",
               "40"};
  // An absolute path without spaces: the variable is split on spaces.
  spec.env["FZM_NAVIGATOR_BIN"] = (bin / "cyclone-navigator").string();
  spec.output = fzm::process::Output::kFile;
  spec.output_file = out_file.string();
  auto child = fzm::process::Child::spawn(spec);
  const auto status = child.wait_for(std::chrono::seconds(50));
  ASSERT_TRUE(status) << "fzm run did not end";
  std::ifstream in(out_file);
  std::string line, json, all;
  while (std::getline(in, line)) {
    all += line + "\n";
    if (!line.empty() && line.front() == '{') json = line;
  }
  fs::remove(out_file);
  EXPECT_EQ(status->code, 0) << status->describe() << "\n" << all;
  ASSERT_FALSE(json.empty()) << all;
  const auto summary = fzm::sim::summary_from_json(json);
  EXPECT_EQ(summary.end, fzm::sim::EndReason::kGoalsMet) << json;
  EXPECT_TRUE(summary.goals_met) << json;
  EXPECT_EQ(summary.collisions, 0u) << json;
  EXPECT_EQ(summary.refused_commands, 0u) << json;
  EXPECT_EQ(summary.lockstep_timeouts, 0u) << json;
  std::printf("cyclone-navigator local_a: %llu steps, %.2f s simulated, %.2f s wall, path %.2f m\n",
              static_cast<unsigned long long>(summary.steps), summary.sim_time_s, summary.wall_time_s,
              summary.robots.empty() ? 0.0 : summary.robots.front().path_length_m);
}

}  // namespace
