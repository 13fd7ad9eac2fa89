// fzm-under-load (under_load.cpp): the command's status is its own, and the
// busy loops never outlive it, not even when it is killed with SIGKILL (as
// ctest's timeout kills a test).
#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "fzm/process/child.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kUnderLoad = (fs::path(FZM_BINARY_DIR) / "bin" / "fzm-under-load").string();

fzm::process::Child start(std::vector<std::string> args) {
  fzm::process::Spec spec;
  spec.argv = {kUnderLoad};
  spec.argv.insert(spec.argv.end(), args.begin(), args.end());
  spec.output = fzm::process::Output::kFile;
  spec.output_file = "/dev/null";
  return fzm::process::Child::spawn(spec);
}

// The pids of `pid`'s children (Linux: /proc/<pid>/task/<pid>/children).
std::vector<pid_t> children_of(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children");
  std::vector<pid_t> out;
  for (pid_t c; in >> c;) out.push_back(c);
  return out;
}

// Gone, or a zombie (dead; whoever adopted it has not reaped it yet).
bool dead(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  if (!in) return true;
  std::string line;
  std::getline(in, line);
  const auto close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'Z';
}

TEST(UnderLoad, ReturnsTheCommandsStatus) {
  auto c = start({"--busy", "2", "--", "sh", "-c", "exit 3"});
  const auto s = c.wait_for(10s);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->shell_code(), 3);
}

TEST(UnderLoad, StopsACommandThatOutlivesMaxSeconds) {
  auto c = start({"--busy", "1", "--max-seconds", "1", "--", "sleep", "30"});
  const auto s = c.wait_for(10s);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->shell_code(), 124);
}

TEST(UnderLoad, RefusesBadArguments) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--busy", "x", "--", "true"}, {"--busy", "2"}, {"--frobnicate"}}) {
    auto c = start(args);
    const auto s = c.wait_for(10s);
    ASSERT_TRUE(s);
    EXPECT_EQ(s->shell_code(), 2);
  }
}

TEST(UnderLoad, TheBusyLoopsDieWithItEvenOnSigkill) {
  auto c = start({"--busy", "2", "--max-seconds", "60", "--", "sleep", "60"});
  std::vector<pid_t> kids;
  for (int i = 0; i < 50 && kids.size() < 3; ++i) {  // two loops and the command
    std::this_thread::sleep_for(100ms);
    kids = children_of(c.pid());
  }
  ASSERT_EQ(kids.size(), 3u);
  ::kill(c.pid(), SIGKILL);  // the helper alone, not its group: no chance to clean up
  ASSERT_TRUE(c.wait_for(5s));
  for (pid_t k : kids) {
    bool gone = false;
    for (int i = 0; i < 50 && !gone; ++i) {
      gone = dead(k);
      if (!gone) std::this_thread::sleep_for(100ms);
    }
    EXPECT_TRUE(gone) << "pid " << k << " outlived fzm-under-load";
    if (!gone) ::kill(k, SIGKILL);
  }
}

}  // namespace
