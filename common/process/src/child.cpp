#include "fzm/process/child.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>
#include <thread>

extern char** environ;

namespace fzm::process {
namespace {

[[noreturn]] void child_fail(int report_fd, int err) {
  // Only async-signal-safe calls between fork and exec.
  (void)!::write(report_fd, &err, sizeof err);
  ::_exit(127);
}

ExitStatus decode(int raw, const struct rusage& usage) {
  ExitStatus s;
  s.user_cpu_s =
      static_cast<double>(usage.ru_utime.tv_sec) + 1e-6 * static_cast<double>(usage.ru_utime.tv_usec);
  s.sys_cpu_s =
      static_cast<double>(usage.ru_stime.tv_sec) + 1e-6 * static_cast<double>(usage.ru_stime.tv_usec);
  if (WIFSIGNALED(raw)) {
    s.signaled = true;
    s.code = WTERMSIG(raw);
  } else {
    s.code = WEXITSTATUS(raw);
  }
  return s;
}

void set_nonblocking_cloexec(int fd) {
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
  ::fcntl(fd, F_SETFD, FD_CLOEXEC);
}

}  // namespace

std::string ExitStatus::describe() const {
  if (signaled)
    return std::string("killed by signal ") + std::to_string(code) + " (" + ::strsignal(code) + ")";
  return "exited with code " + std::to_string(code);
}

Child Child::spawn(const Spec& spec) {
  if (spec.argv.empty()) throw std::system_error(EINVAL, std::generic_category(), "spawn: empty argv");

  // Everything the child needs is prepared before fork: no allocation after.
  std::vector<std::string> env_strings;
  for (char** e = environ; *e != nullptr; ++e) {
    std::string_view kv(*e);
    const auto eq = kv.find('=');
    const std::string key(kv.substr(0, eq));
    if (!spec.env.contains(key)) env_strings.emplace_back(kv);
  }
  for (const auto& [k, v] : spec.env) env_strings.push_back(k + "=" + v);
  std::vector<char*> envp;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::vector<std::string> args = spec.argv;
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0) throw std::system_error(errno, std::generic_category(), "pipe");
  int out[2] = {-1, -1};
  int err[2] = {-1, -1};
  if (spec.output == Output::kPipe && (::pipe(out) != 0 || ::pipe(err) != 0)) {
    throw std::system_error(errno, std::generic_category(), "pipe");
  }
  int stdin_fd = -1;
  if (!spec.inherit_stdin) {
    stdin_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (stdin_fd < 0) throw std::system_error(errno, std::generic_category(), "open /dev/null");
  }
  int file_fd = -1;
  if (spec.output == Output::kFile || spec.output == Output::kDiscard) {
    const char* path = spec.output == Output::kFile ? spec.output_file.c_str() : "/dev/null";
    file_fd = ::open(path, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (file_fd < 0) throw std::system_error(errno, std::generic_category(), std::string("open ") + path);
  }
  const pid_t parent = ::getpid();

  const pid_t pid = ::fork();
  if (pid < 0) throw std::system_error(errno, std::generic_category(), "fork");
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl
    sigset_t all;
    sigemptyset(&all);
    ::sigprocmask(SIG_SETMASK, &all, nullptr);
    for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGUSR1, SIGUSR2, SIGCHLD}) ::signal(sig, SIG_DFL);
    if (spec.output == Output::kPipe) {
      ::dup2(out[1], STDOUT_FILENO);
      ::dup2(err[1], STDERR_FILENO);
      ::close(out[0]);
      ::close(out[1]);
      ::close(err[0]);
      ::close(err[1]);
    } else if (file_fd >= 0) {
      ::dup2(file_fd, STDOUT_FILENO);
      ::dup2(file_fd, STDERR_FILENO);
    }
    if (stdin_fd >= 0) ::dup2(stdin_fd, STDIN_FILENO);
    ::close(report[0]);
    if (!spec.working_dir.empty() && ::chdir(spec.working_dir.c_str()) != 0) child_fail(report[1], errno);
    ::execvpe(argv[0], argv.data(), envp.data());
    child_fail(report[1], errno);
  }

  ::setpgid(pid, pid);  // also from the parent, so the group exists before we signal it
  ::close(report[1]);
  if (file_fd >= 0) ::close(file_fd);
  if (stdin_fd >= 0) ::close(stdin_fd);
  Child child;
  child.pid_ = pid;
  if (spec.output == Output::kPipe) {
    ::close(out[1]);
    ::close(err[1]);
    child.out_fd_ = out[0];
    child.err_fd_ = err[0];
    set_nonblocking_cloexec(out[0]);
    set_nonblocking_cloexec(err[0]);
  }
  int exec_errno = 0;
  ssize_t n;
  do {
    n = ::read(report[0], &exec_errno, sizeof exec_errno);
  } while (n < 0 && errno == EINTR);
  ::close(report[0]);
  if (n > 0) {
    int raw = 0;
    ::waitpid(pid, &raw, 0);
    child.pid_ = -1;
    throw std::system_error(exec_errno, std::generic_category(), "cannot start '" + spec.argv[0] + "'");
  }
  return child;
}

Child::Child(Child&& other) noexcept
    : pid_(other.pid_), out_fd_(other.out_fd_), err_fd_(other.err_fd_), status_(other.status_) {
  other.pid_ = -1;
  other.out_fd_ = -1;
  other.err_fd_ = -1;
}

Child& Child::operator=(Child&& other) noexcept {
  if (this != &other) {
    if (pid_ > 0 && !status_) terminate();
    close_fds();
    pid_ = other.pid_;
    out_fd_ = other.out_fd_;
    err_fd_ = other.err_fd_;
    status_ = other.status_;
    other.pid_ = -1;
    other.out_fd_ = -1;
    other.err_fd_ = -1;
  }
  return *this;
}

Child::~Child() {
  if (pid_ > 0 && !status_) terminate();
  close_fds();
}

void Child::close_fds() {
  if (out_fd_ >= 0) ::close(out_fd_);
  if (err_fd_ >= 0) ::close(err_fd_);
  out_fd_ = err_fd_ = -1;
}

std::optional<ExitStatus> Child::poll() {
  if (status_ || pid_ <= 0) return status_;
  int raw = 0;
  struct rusage usage {};
  const pid_t r = ::wait4(pid_, &raw, WNOHANG, &usage);
  if (r == pid_) status_ = decode(raw, usage);
  return status_;
}

std::optional<ExitStatus> Child::wait_for(std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  auto pause = std::chrono::microseconds(200);
  while (!poll()) {
    if (std::chrono::steady_clock::now() >= until) return std::nullopt;
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::microseconds(20000));
  }
  return status_;
}

void Child::signal_group(int sig) const {
  if (pid_ > 0 && !status_) ::kill(-pid_, sig);
}

ExitStatus Child::terminate(std::chrono::milliseconds grace) {
  if (auto s = poll()) {
    ::kill(-pid_, SIGKILL);  // the leader ended; leave nothing of its group behind
    return *s;
  }
  signal_group(SIGTERM);
  if (auto s = wait_for(grace)) {
    ::kill(-pid_, SIGKILL);
    return *s;
  }
  ::kill(-pid_, SIGKILL);
  int raw = 0;
  struct rusage usage {};
  ::wait4(pid_, &raw, 0, &usage);
  status_ = decode(raw, usage);
  return *status_;
}

}  // namespace fzm::process
