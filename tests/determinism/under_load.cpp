// fzm-under-load: runs one command while N busy loops load the CPUs, for the
// determinism tests (issue 14: every lockstep run bit-identical "on a
// loaded machine"). A test is `fzm-under-load --busy 2 -- fzm run S
// --repeat 5 --check-expected`; the command's exit status is this
// program's.
//
// The busy loops must never outlive the test, whatever happens to it, so
// each is bounded three ways, none of which needs this program to be
// alive and well:
//  - alarm(max seconds) in the loop itself: SIGALRM's default action ends
//    it, even if everything else here fails;
//  - PR_SET_PDEATHSIG SIGKILL: the kernel kills it when this program dies
//    (ctest's timeout kills us with SIGKILL, a trap could not run);
//  - it polls getppid() and leaves once it has been reparented (the
//    window before prctl() took effect).
// And normally this program SIGKILLs and reaps them once the command ends.
// The command gets PR_SET_PDEATHSIG SIGTERM (fzm run stops its run and its
// processes on SIGTERM) and SIGTERM at --max-seconds, SIGKILL 10 s later.
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

void usage(std::FILE* to) {
  std::fprintf(to,
               "usage: fzm-under-load [--busy N] [--max-seconds S] -- COMMAND [ARGS...]\n"
               "Runs COMMAND while N busy loops (default 2) load the CPUs; returns COMMAND's exit\n"
               "status (128+signal if it was killed, 124 if it outlived --max-seconds, default 600).\n"
               "The busy loops end with COMMAND, and in any case after S seconds or when this\n"
               "program dies.\n");
}

[[noreturn]] void busy_loop(pid_t parent, unsigned max_seconds) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(0);  // the parent died before prctl()
  ::alarm(max_seconds);
  volatile std::uint64_t x = 0;
  for (;;) {
    for (int i = 0; i < (1 << 22); ++i) x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    if (::getppid() != parent) ::_exit(0);
  }
}

double seconds(const timeval& t) {
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) / 1e6;
}

}  // namespace

int main(int argc, char** argv) {
  int busy = 2;
  unsigned max_seconds = 600;
  int i = 1;
  for (; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--") {
      ++i;
      break;
    }
    if (a == "-h" || a == "--help") {
      usage(stdout);
      return 0;
    }
    if ((a == "--busy" || a == "--max-seconds") && i + 1 < argc) {
      char* end = nullptr;
      const long v = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || v < (a == "--busy" ? 0 : 1) || v > 100000) {
        std::fprintf(stderr, "fzm-under-load: %s: bad value '%s'\n", a.c_str(), argv[i]);
        return 2;
      }
      (a == "--busy" ? busy = static_cast<int>(v) : max_seconds = static_cast<unsigned>(v));
      continue;
    }
    std::fprintf(stderr, "fzm-under-load: unknown argument '%s'\n", a.c_str());
    usage(stderr);
    return 2;
  }
  if (i >= argc) {
    std::fprintf(stderr, "fzm-under-load: no command after --\n");
    usage(stderr);
    return 2;
  }

  // Signals are taken with sigtimedwait(); children get the old mask back.
  sigset_t waited, old;
  sigemptyset(&waited);
  for (int s : {SIGCHLD, SIGTERM, SIGINT, SIGHUP}) sigaddset(&waited, s);
  ::sigprocmask(SIG_BLOCK, &waited, &old);

  const pid_t self = ::getpid();
  std::vector<pid_t> loops;
  for (int k = 0; k < busy; ++k) {
    const pid_t pid = ::fork();
    if (pid < 0) {
      std::perror("fzm-under-load: fork");
      break;  // the ones already started are killed below
    }
    if (pid == 0) {
      ::sigprocmask(SIG_SETMASK, &old, nullptr);
      busy_loop(self, max_seconds + 30);
    }
    loops.push_back(pid);
  }

  const auto start = std::chrono::steady_clock::now();
  const pid_t command = static_cast<int>(loops.size()) == busy ? ::fork() : -1;
  if (command == 0) {
    ::sigprocmask(SIG_SETMASK, &old, nullptr);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != self) ::_exit(128 + SIGTERM);
    ::execvp(argv[i], argv + i);
    std::fprintf(stderr, "fzm-under-load: cannot run %s: %s\n", argv[i], std::strerror(errno));
    ::_exit(127);
  }

  int result = 1;
  if (command > 0) {
    std::fprintf(stderr, "fzm-under-load: %d busy loop(s) running beside: %s\n", busy, argv[i]);
    bool term_sent = false, kill_sent = false;
    int forwarded = 0;
    for (;;) {
      int status = 0;
      const pid_t done = ::waitpid(command, &status, WNOHANG);
      if (done == command) {
        result = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        if (term_sent && forwarded == 0) result = 124;
        if (forwarded != 0) result = 128 + forwarded;
        break;
      }
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (!term_sent && elapsed > max_seconds) {
        std::fprintf(stderr, "fzm-under-load: the command outlived %u s; stopping it\n", max_seconds);
        ::kill(command, SIGTERM);
        term_sent = true;
      }
      if (term_sent && !kill_sent && elapsed > max_seconds + 10.0) {
        ::kill(command, SIGKILL);
        kill_sent = true;
      }
      const timespec tick{0, 200 * 1000 * 1000};
      const int sig = ::sigtimedwait(&waited, nullptr, &tick);
      if (sig == SIGTERM || sig == SIGINT || sig == SIGHUP) {
        // Stopped from outside (ctest, Ctrl-C): the command stops its own children.
        ::kill(command, SIGTERM);
        forwarded = sig;
        term_sent = true;
      }
    }
  }

  double cpu = 0.0;
  for (pid_t p : loops) ::kill(p, SIGKILL);
  for (pid_t p : loops) {
    int status = 0;
    rusage use{};
    if (::wait4(p, &status, 0, &use) == p) cpu += seconds(use.ru_utime) + seconds(use.ru_stime);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr,
               "fzm-under-load: the command took %.1f s; the busy loops used %.1f s of CPU (%.2f cores)\n",
               wall, cpu, wall > 0 ? cpu / wall : 0.0);
  return result;
}
