#include <poll.h>

#include <csignal>
#include <stdexcept>
#include <thread>

#include "fzm/process/binaries.hpp"
#include "fzm/process/line_splitter.hpp"
#include "fzm/testing/harness.hpp"

namespace fzm::testing {

std::string bin_dir() {
  return FZM_BIN_DIR;
}

std::vector<std::string> command_for(const std::string& binary, const std::vector<std::string>& args) {
  std::vector<std::string> command = process::command_for(binary, {bin_dir()});
  command.insert(command.end(), args.begin(), args.end());
  return command;
}

ProcessGroup::ProcessGroup(int domain_id) : domain_id_(domain_id) {}

ProcessGroup::~ProcessGroup() {
  stop_all();
}

process::Child& ProcessGroup::start(const std::string& name, std::vector<std::string> argv,
                                    std::map<std::string, std::string> env, process::Output output) {
  env.emplace("FZM_DOMAIN", std::to_string(domain_id_));
  process::Spec spec;
  spec.argv = std::move(argv);
  spec.env = std::move(env);
  spec.output = output;
  auto child = std::make_unique<process::Child>(process::Child::spawn(spec));
  children_.emplace_back(name, std::move(child));
  return *children_.back().second;
}

process::Child& ProcessGroup::get(const std::string& name) {
  for (auto& [n, c] : children_) {
    if (n == name) return *c;
  }
  throw std::out_of_range("no process named " + name);
}

std::map<std::string, process::ExitStatus> ProcessGroup::stop_all(std::chrono::milliseconds grace) {
  std::map<std::string, process::ExitStatus> result;
  for (auto& [name, child] : children_) child->signal_group(SIGTERM);
  for (auto& [name, child] : children_) result[name] = child->terminate(grace);
  children_.clear();
  return result;
}

bool wait_until(const std::function<bool()>& condition, std::chrono::milliseconds timeout,
                std::chrono::milliseconds poll) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (condition()) return true;
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(poll);
  }
}

namespace {

// Reads lines from `fd` until `match` holds for one, the stream ends or the
// timeout passes.
bool read_lines_until(int fd, const std::function<bool(std::string_view)>& match,
                      std::chrono::milliseconds timeout, std::vector<std::string>* seen) {
  bool found = false;
  process::LineSplitter splitter([&](std::string_view l) {
    if (seen != nullptr) seen->emplace_back(l);
    if (match(l)) found = true;
  });
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!found) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd pfd{fd, POLLIN, 0};
    if (::poll(&pfd, 1, static_cast<int>(left.count())) > 0) {
      if (!splitter.read_from(fd)) {
        splitter.flush();
        return found;
      }
    }
  }
  return true;
}

}  // namespace

bool wait_for_line(process::Child& child, const std::string& line, std::chrono::milliseconds timeout,
                   std::vector<std::string>* seen) {
  if (child.stdout_fd() < 0) throw std::logic_error("wait_for_line needs a child started with Output::kPipe");
  return read_lines_until(
      child.stdout_fd(), [&line](std::string_view l) { return l == line; }, timeout, seen);
}

bool wait_for_log(process::Child& child, const std::string& text, std::chrono::milliseconds timeout,
                  std::vector<std::string>* seen) {
  if (child.stderr_fd() < 0) throw std::logic_error("wait_for_log needs a child started with Output::kPipe");
  return read_lines_until(
      child.stderr_fd(), [&text](std::string_view l) { return l.find(text) != std::string_view::npos; },
      timeout, seen);
}

}  // namespace fzm::testing
