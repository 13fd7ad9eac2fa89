// fzm-test-launchee: a process for the launcher's integration tests to
// supervise. It records each start (and any grandchild it spawns) in a file,
// so tests check restarts and orphans by pid, not by reading logs; it can
// fail after a while, fail only its first N runs, ignore SIGTERM, or leave a
// grandchild in its process group.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

namespace {

volatile sig_atomic_t g_stop = 0;
void on_term(int) {
  g_stop = 1;
}

long long monotonic_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// One O_APPEND write per line, so concurrent writers never interleave.
void record(const std::string& file, const std::string& line) {
  if (file.empty()) return;
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return;
  const std::string text = line + "\n";
  (void)!::write(fd, text.data(), text.size());
  ::close(fd);
}

int starts_recorded(const std::string& file) {
  std::ifstream in(file);
  int n = 0;
  for (std::string line; std::getline(in, line);) n += line.rfind("start ", 0) == 0 ? 1 : 0;
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Test process supervised by fzm launch in the launcher's integration tests",
               "fzm-test-launchee"};
  std::string record_file;
  int exit_after_ms = -1;
  int code = 1;
  int fail_first = -1;
  bool ignore_term = false;
  bool grandchild = false;
  std::string say;
  app.add_option("--record", record_file,
                 "append 'start <pid> <monotonic ms>' (and 'grandchild <pid>') here");
  app.add_option("--exit-after-ms", exit_after_ms, "exit after this long (default: run until signalled)");
  app.add_option("--code", code, "exit code for --exit-after-ms")->capture_default_str();
  app.add_option("--fail-first", fail_first,
                 "with --exit-after-ms: fail only while the record file holds at most this many starts, "
                 "then run until signalled");
  app.add_flag("--ignore-term", ignore_term, "ignore SIGTERM (only SIGKILL ends it)");
  app.add_flag("--grandchild", grandchild, "fork a grandchild that sleeps in the same process group");
  app.add_option("--say", say, "print this line on stdout and stderr at start");
  CLI11_PARSE(app, argc, argv);

  record(record_file, "start " + std::to_string(::getpid()) + " " + std::to_string(monotonic_ms()));
  if (!say.empty()) {
    std::printf("%s\n", say.c_str());
    std::fflush(stdout);
    std::fprintf(stderr, "%s (stderr)\n", say.c_str());
  }
  if (grandchild) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      // Ignores SIGTERM too: only the group's SIGKILL may end it.
      ::signal(SIGTERM, SIG_IGN);
      for (;;) ::pause();
    }
    record(record_file, "grandchild " + std::to_string(pid));
  }
  struct sigaction sa {};
  sa.sa_handler = ignore_term ? SIG_IGN : on_term;
  ::sigaction(SIGTERM, &sa, nullptr);
  ::sigaction(SIGINT, &sa, nullptr);

  const bool fails = exit_after_ms >= 0 && (fail_first < 0 || starts_recorded(record_file) <= fail_first);
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(exit_after_ms);
  while (g_stop == 0) {
    if (fails && std::chrono::steady_clock::now() >= until) return code;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return 0;
}
