#pragma once
// Child processes that cannot outlive their parent: each child leads its own
// process group (so signalling the group reaches whatever it started), gets
// PR_SET_PDEATHSIG(SIGKILL) so it dies if the parent dies however it dies,
// and starts with a clean signal mask (fzm processes block SIGINT/SIGTERM
// for sigwait; that mask must not leak into children).
//
// Used by the launcher (`fzm launch`) and the test harness.
//
// Caveat: Linux sends the death signal when the *thread* that forked exits.
// Spawn from a thread that lives as long as the child (normally main).

#include <sys/types.h>

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace fzm::process {

enum class Output {
  kInherit,  // the child writes where the parent does
  kPipe,     // readable through stdout_fd() / stderr_fd()
  kFile,     // appended to Spec::output_file (stdout and stderr)
  kDiscard,  // /dev/null
};

struct Spec {
  std::vector<std::string> argv;              // argv[0] is looked up on PATH
  std::map<std::string, std::string> env;     // added to (or replacing in) the parent's environment
  std::string working_dir;                    // empty: the parent's
  Output output = Output::kInherit;
  std::string output_file;                    // for Output::kFile
  // Children lead their own process group, so one reading the terminal would
  // be stopped by SIGTTIN: by default their stdin is /dev/null.
  bool inherit_stdin = false;
};

// How a child ended, in the shell's convention: exit code, or 128 + signal.
struct ExitStatus {
  bool signaled = false;
  int code = 0;  // exit code, or the signal number when signaled
  // CPU time the child and the descendants it reaped used (wait4's rusage).
  double user_cpu_s = 0.0;
  double sys_cpu_s = 0.0;
  int shell_code() const { return signaled ? 128 + code : code; }
  bool success() const { return !signaled && code == 0; }
  std::string describe() const;
};

class Child {
 public:
  // Starts the child; throws std::system_error when it cannot be started
  // (including when argv[0] cannot be executed).
  static Child spawn(const Spec& spec);

  Child(Child&& other) noexcept;
  Child& operator=(Child&& other) noexcept;
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  // A child still running is terminated (SIGTERM, then SIGKILL after 3 s).
  ~Child();

  pid_t pid() const { return pid_; }
  int stdout_fd() const { return out_fd_; }
  int stderr_fd() const { return err_fd_; }

  // Reaps the child if it has ended; never blocks.
  std::optional<ExitStatus> poll();
  // Waits up to `timeout` for the child to end.
  std::optional<ExitStatus> wait_for(std::chrono::milliseconds timeout);
  bool running() { return !poll().has_value(); }
  std::optional<ExitStatus> status() const { return status_; }

  // Sends `sig` to the child's whole process group.
  void signal_group(int sig) const;
  // SIGTERM to the group, up to `grace` to end, then SIGKILL; reaps it.
  ExitStatus terminate(std::chrono::milliseconds grace = std::chrono::milliseconds(3000));

 private:
  Child() = default;
  void close_fds();

  pid_t pid_ = -1;
  int out_fd_ = -1;
  int err_fd_ = -1;
  std::optional<ExitStatus> status_;
};

}  // namespace fzm::process
