// fzm/app/progress.hpp: the text of the line, and that it is drawn on a
// terminal only (a pseudo-terminal stands in for one) and erased after.
#include <fcntl.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "fzm/app/progress.hpp"

namespace fzm::app {
namespace {

TEST(ProgressLine, TextShowsShareCountTimeAndEta) {
  EXPECT_EQ(progress_text("export", 250, 1000, 10.0, "samples", 200),
            "export   25%  250/1000  0m10s  ETA 0m30s  samples");
  EXPECT_EQ(progress_text("run", 7, 0, 61.0, "", 200), "run  7  1m01s");             // total unknown
  EXPECT_EQ(progress_text("run", 10, 10, 0.4, "", 200), "run  100%  10/10  0m00s");  // done: no ETA
  EXPECT_EQ(progress_text("a long label", 1, 2, 0, "detail", 10).size(), 9U);        // never wraps
  EXPECT_EQ(progress_duration(3725), "1h02m05s");
}

// Standard error replaced by `fd` for the scope.
struct StderrTo {
  explicit StderrTo(int fd) : saved(::dup(STDERR_FILENO)) {
    std::fflush(stderr);
    ::dup2(fd, STDERR_FILENO);
  }
  ~StderrTo() {
    std::fflush(stderr);
    ::dup2(saved, STDERR_FILENO);
    ::close(saved);
  }
  int saved;
};

std::string drain(int fd) {
  std::string out;
  char buf[512];
  for (;;) {
    const auto n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  return out;
}

TEST(ProgressLine, DrawsOnATerminalAndErasesItself) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  const int slave = ::open(::ptsname(master), O_RDWR | O_NOCTTY);
  ASSERT_GE(slave, 0);
  ::setenv("TERM", "xterm", 1);
  {
    StderrTo redirect(slave);
    ProgressLine line("work", true, std::chrono::milliseconds(0));
    EXPECT_TRUE(line.active());
    line.update(1, 4, "first");
    line.update(4, 4, "last");
    line.clear();
    line.clear();  // idempotent: nothing more
  }
  ::fcntl(master, F_SETFL, O_NONBLOCK);
  const auto out = drain(master);
  EXPECT_NE(out.find("\r\033[Kwork   25%  1/4"), std::string::npos) << out;
  EXPECT_NE(out.find("\r\033[Kwork  100%  4/4"), std::string::npos) << out;
  EXPECT_EQ(out.substr(out.size() - 4), "\r\033[K") << out;  // erased at the end
  EXPECT_EQ(out.find("\r\033[K\r\033[K"), std::string::npos) << "cleared twice";
  {
    ProgressLine disabled("work", false);  // --json, say
    EXPECT_FALSE(disabled.active());
  }
  ::close(slave);
  ::close(master);
}

TEST(ProgressLine, WritesNothingWhenStandardErrorIsNotATerminal) {
  int p[2];
  ASSERT_EQ(::pipe(p), 0);
  {
    StderrTo redirect(p[1]);
    ProgressLine line("work", true, std::chrono::milliseconds(0));
    EXPECT_FALSE(line.active());
    line.update(1, 2, "x");
    line.clear();
  }
  ::close(p[1]);
  EXPECT_EQ(drain(p[0]), "");
  ::close(p[0]);
}

}  // namespace
}  // namespace fzm::app
