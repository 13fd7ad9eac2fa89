// run_deployment in-process, with what `fzm run` asks of it beyond a
// deployment file: one log file per process, a wall-clock deadline, and a
// report of how each process ended.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "fzm/launcher/runtime.hpp"

namespace fzm::launcher {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

ProcessSpec shell(const std::string& name, const std::string& script, const fs::path& log) {
  ProcessSpec p;
  p.name = name;
  p.command = p.executable = "/bin/sh";
  p.args = {"-c", script};
  p.service = false;
  p.output = ProcessSpec::Output::kFile;
  p.log_file = log.string();
  p.stop_grace = 2000ms;
  return p;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(LaunchRuntime, LogFilesDeadlineAndReport) {
  const fs::path dir = fs::temp_directory_path() / ("fzm-runtime-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  Deployment d;
  d.name = "runtime-test";
  d.processes = {shell("talker", "echo hello; echo oops >&2; exec sleep 30", dir / "talker.log"),
                 shell("quitter", "exit 4", dir / "quitter.log")};
  d.processes[1].required = false;
  SignalFd signals(launcher_signals());
  RunReport report;
  RuntimeOptions options;
  std::ostringstream out, err;
  options.out = &out;
  options.err = &err;
  options.log = false;
  options.report = &report;
  options.deadline = Clock::now() + 500ms;
  const auto t0 = Clock::now();
  run_deployment(d, signals, options);
  EXPECT_LT(Clock::now() - t0, 5s);
  EXPECT_TRUE(report.deadline_passed);
  ASSERT_EQ(report.processes.size(), 2U);
  EXPECT_EQ(report.processes[0].state, ProcState::kStopped);
  EXPECT_EQ(report.processes[1].state, ProcState::kFailed);
  ASSERT_TRUE(report.processes[1].last_exit);
  EXPECT_EQ(report.processes[1].last_exit->code, 4);
  EXPECT_EQ(read(dir / "talker.log"), "hello\noops\n");
  EXPECT_EQ(out.str(), "");  // nothing prefixed, no launcher lines
  EXPECT_EQ(err.str(), "");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fzm::launcher
