// `fzm run --repeat / --write-expected / --check-expected` end to end, on a
// scenario that is deterministic whatever the services do: a copy of
// tests/sim/data/hall_goal.yaml (fzm-sim + fzm-test-controller, a few
// dozen steps), in a folder of its own so its expected file is the test's.
// The `fzm` binary is run as a user runs it; each run leases its own domain.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fzm/cli/expected.hpp"
#include "fzm/cli/repeat.hpp"
#include "fzm/process/child.hpp"

namespace fzm::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

const fs::path kBin = fs::path(FZM_BINARY_DIR) / "bin";

struct Result {
  int status = -1;
  std::string output;  // stdout and stderr
};

class FzmRunRepeat : public ::testing::Test {
 protected:
  FzmRunRepeat() : dir_(fs::temp_directory_path() / ("fzm-run-repeat-" + std::to_string(::getpid()))) {
    fs::create_directories(dir_);
    fs::copy_file(fs::path(FZM_SOURCE_DIR) / "tests/sim/data/hall_goal.yaml", scenario_,
                  fs::copy_options::overwrite_existing);
    fs::remove(expected_);
  }
  ~FzmRunRepeat() override { fs::remove_all(dir_); }

  Result fzm_run(std::vector<std::string> args) {
    process::Spec spec;
    spec.argv = {(kBin / "fzm").string(), "run", scenario_.string(), "--timeout", "60", "--logs",
                 (dir_ / "logs").string()};
    spec.argv.insert(spec.argv.end(), args.begin(), args.end());
    spec.output = process::Output::kFile;
    spec.output_file = (dir_ / "out.txt").string();
    auto child = process::Child::spawn(spec);
    auto status = child.wait_for(std::chrono::seconds(200));
    if (!status) status = child.terminate(std::chrono::milliseconds(5000));
    Result r;
    r.status = status->shell_code();
    std::ifstream in(dir_ / "out.txt");
    std::stringstream s;
    s << in.rdbuf();
    r.output = s.str();
    return r;
  }

  fs::path dir_;
  fs::path scenario_ = dir_ / "hall_goal.yaml";
  fs::path expected_ = dir_ / "hall_goal.expected.json";
};

TEST_F(FzmRunRepeat, WritesTheExpectedFileThenEveryRunMatchesIt) {
  const auto w = fzm_run({"--repeat", "3", "--write-expected"});
  ASSERT_EQ(w.status, 0) << w.output;
  EXPECT_THAT(w.output, HasSubstr("run   1/3  goals_met"));
  EXPECT_THAT(w.output, HasSubstr("run   3/3  goals_met"));
  EXPECT_THAT(w.output, HasSubstr("1 distinct hash: "));
  EXPECT_THAT(w.output, HasSubstr("(3 of 3 runs, "));
  EXPECT_THAT(w.output, HasSubstr("wrote " + expected_.string()));
  const Expected e = read_expected_file(expected_);
  EXPECT_EQ(e.scenario, "hall_goal");
  EXPECT_EQ(e.end_reason, "goals_met");
  EXPECT_GT(e.steps, 10u);
  EXPECT_EQ(e.state_hash.size(), 16u);
  EXPECT_EQ(e.runs, 3);
  EXPECT_EQ(e.refresh, "fzm run " + scenario_.string() + " --repeat 3 --write-expected");

  const auto c = fzm_run({"--repeat", "2", "--check-expected"});
  EXPECT_EQ(c.status, 0) << c.output;
  EXPECT_THAT(c.output, HasSubstr("every run matches"));
  const auto one = fzm_run({"--check-expected"});  // without --repeat: one run, checked
  EXPECT_EQ(one.status, 0) << one.output;
  EXPECT_THAT(one.output, HasSubstr("run   1/1  goals_met"));
}

TEST_F(FzmRunRepeat, AStaleExpectationFailsWithHowToRefreshIt) {
  ASSERT_EQ(fzm_run({"--write-expected"}).status, 0);
  Expected e = read_expected_file(expected_);
  const std::string observed = e.state_hash;
  e.state_hash = "0000000000000000";
  e.steps += 1;
  write_expected_file(expected_, e);
  const auto c = fzm_run({"--repeat", "2", "--check-expected"});
  EXPECT_EQ(c.status, kExitExpectedMismatch) << c.output;
  EXPECT_THAT(c.output, HasSubstr(expected_.string() + ": run 1 of 2 differs from the recorded result"));
  EXPECT_THAT(c.output, HasSubstr("recorded 0000000000000000  observed " + observed));
  EXPECT_THAT(c.output, HasSubstr("steps       recorded " + std::to_string(e.steps)));
  EXPECT_THAT(c.output, HasSubstr("If this change is intended, refresh it with:\n  fzm run " +
                                  scenario_.string() + " --repeat 2 --write-expected"));
}

TEST_F(FzmRunRepeat, AMissingExpectedFileIsAnErrorBeforeAnyRun) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto c = fzm_run({"--repeat", "5", "--check-expected"});
  EXPECT_EQ(c.status, kExitExpectedUnreadable) << c.output;
  EXPECT_THAT(c.output, HasSubstr(expected_.string() + ": cannot open"));
  EXPECT_THAT(c.output, HasSubstr("fzm run " + scenario_.string() + " --repeat 5 --write-expected"));
  EXPECT_THAT(c.output, Not(HasSubstr("run   1/5")));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
}

TEST_F(FzmRunRepeat, JsonIsOneObjectWithEveryRun) {
  const auto j = fzm_run({"--repeat", "2", "--json"});
  EXPECT_EQ(j.status, 0) << j.output;
  std::string line;
  std::istringstream in(j.output);
  std::string json;
  while (std::getline(in, line)) {
    if (!line.empty() && line.front() == '{') json = line;
  }
  EXPECT_THAT(json, HasSubstr("\"repeat\":2"));
  EXPECT_THAT(json, HasSubstr("{\"run\":2,\"exit_status\":0,\"summary\":true,\"end_reason\":\"goals_met\""));
  EXPECT_THAT(json, HasSubstr("\"runs\":2,\"steps\":["));
  EXPECT_THAT(json, HasSubstr("\"exit_status\":0,\"message\":\"\"}"));
}

TEST_F(FzmRunRepeat, UsageErrors) {
  EXPECT_EQ(fzm_run({"--check-expected", "--write-expected"}).status, 2);
  EXPECT_EQ(fzm_run({"--repeat", "2", "--record", (dir_ / "r.db").string()}).status, 2);
  EXPECT_NE(fzm_run({"--repeat", "0"}).status, 0);
}

}  // namespace
}  // namespace fzm::cli
