#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <system_error>

#include "fzm/process/child.hpp"
#include "fzm/process/line_splitter.hpp"

namespace {

using namespace std::chrono_literals;
using fzm::process::Child;
using fzm::process::Output;

std::string read_all(Child& child) {
  std::string out;
  fzm::process::LineSplitter lines([&](std::string_view l) { out.append(l).append("\n"); });
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (lines.read_from(child.stdout_fd()) && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(5ms);
  }
  return out;
}

TEST(Child, ExitCodeAndSignalFollowTheShellConvention) {
  auto ok = Child::spawn({.argv = {"sh", "-c", "exit 3"}});
  auto s = ok.wait_for(10s);
  ASSERT_TRUE(s);
  EXPECT_FALSE(s->signaled);
  EXPECT_EQ(s->shell_code(), 3);

  auto killed = Child::spawn({.argv = {"sh", "-c", "kill -9 $$"}});
  s = killed.wait_for(10s);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->signaled);
  EXPECT_EQ(s->shell_code(), 128 + SIGKILL);
}

TEST(Child, ExitStatusCarriesTheChildsCpuTime) {
  // A shell loop burns user time; a sleep burns next to none.
  auto busy = Child::spawn({.argv = {"sh", "-c", "i=0; while [ $i -lt 300000 ]; do i=$((i+1)); done"}});
  auto s = busy.wait_for(60s);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->success());
  EXPECT_GT(s->user_cpu_s + s->sys_cpu_s, 0.02);
  auto idle = Child::spawn({.argv = {"sleep", "0.3"}});
  s = idle.wait_for(10s);
  ASSERT_TRUE(s);
  EXPECT_LT(s->user_cpu_s + s->sys_cpu_s, 0.2);
  // And after terminate(), too (its reaping path is wait4's as well).
  auto looping = Child::spawn({.argv = {"sh", "-c", "while :; do :; done"}});
  std::this_thread::sleep_for(300ms);
  const auto t = looping.terminate(1000ms);
  EXPECT_TRUE(t.signaled);
  EXPECT_GT(t.user_cpu_s + t.sys_cpu_s, 0.05);
}

TEST(Child, ExecFailureIsAnErrorAtSpawn) {
  EXPECT_THROW(Child::spawn({.argv = {"/nonexistent/fzm-no-such-binary"}}), std::system_error);
  EXPECT_THROW(Child::spawn({.argv = {}}), std::system_error);
}

TEST(Child, EnvironmentIsAddedAndStdinIsDevNull) {
  auto c = Child::spawn({.argv = {"sh", "-c", "echo $FZM_X; cat; echo done"},
                         .env = {{"FZM_X", "forty-two"}},
                         .output = Output::kPipe});
  EXPECT_EQ(read_all(c), "forty-two\ndone\n");  // cat saw end of file at once
  ASSERT_TRUE(c.wait_for(10s));
}

TEST(Child, TerminateReachesTheWholeGroupAndEscalatesToSigkill) {
  const std::string pidfile = ::testing::TempDir() + "/fzm_child_grandchild.pid";
  // The leader ignores SIGTERM and leaves a grandchild in its group.
  auto c = Child::spawn({.argv = {"sh", "-c", "trap '' TERM; sleep 60 & echo $! > " + pidfile + "; wait"}});
  pid_t grandchild = 0;
  for (int i = 0; i < 500 && grandchild == 0; ++i) {
    std::ifstream in(pidfile);
    in >> grandchild;
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_GT(grandchild, 0);
  const auto s = c.terminate(300ms);
  EXPECT_TRUE(s.signaled);
  // The grandchild is gone (or a zombie about to be reaped by init).
  bool gone = false;
  for (int i = 0; i < 300 && !gone; ++i) {
    std::ifstream stat("/proc/" + std::to_string(grandchild) + "/stat");
    std::string pid, comm, state;
    gone = !(stat >> pid >> comm >> state) || state == "Z";
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_TRUE(gone);
}

TEST(LineSplitter, SplitsAcrossChunksAndFlushesTheTail) {
  std::vector<std::string> lines;
  fzm::process::LineSplitter s([&](std::string_view l) { lines.emplace_back(l); });
  s.feed("ab");
  s.feed("c\nde\n\nf");
  EXPECT_EQ(lines, (std::vector<std::string>{"abc", "de", ""}));
  s.flush();
  EXPECT_EQ(lines.back(), "f");
}

}  // namespace
