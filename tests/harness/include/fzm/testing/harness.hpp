#pragma once
// The test harness for multi-process tests.
//
//   fzm::testing::DomainLease domain;                 // a free DDS domain id, held until destroyed
//   fzm::testing::ProcessGroup procs(domain.id());    // children get FZM_DOMAIN=<id>
//   procs.start("sim", fzm::testing::command_for("fzm-sim", {"--scenario", path}));
//   fzm::dds::Participant participant({.domain_id = domain.id()});
//   ASSERT_TRUE(fzm::testing::wait_until([&] { return reader.matched() > 0; }, 10s));
//   // leaving scope: every child is stopped (SIGTERM, then SIGKILL) and reaped
//
// command_for("fzm-navigator") resolves a project binary in the build tree,
// unless $FZM_NAVIGATOR_BIN names another command (split as a shell would): that is
// how a replacement component runs the same tests. The rule is
// fzm::process::command_for (fzm/process/binaries.hpp), the same `fzm run`
// and the launcher use.

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "fzm/dds/domain_lease.hpp"
#include "fzm/process/child.hpp"

namespace fzm::testing {

using namespace std::chrono_literals;

// A DDS domain id no other test or `fzm run` uses, held until destroyed
// (fzm::dds::DomainLease: an flock on /tmp/fzm-test-domains/<id>.lock).
using DomainLease = dds::DomainLease;

// The command that runs `binary` with `args`: the override if set
// (fzm::process::override_variable: "fzm-sim" -> FZM_SIM_BIN), else the
// build tree's bin/<binary>.
std::vector<std::string> command_for(const std::string& binary, const std::vector<std::string>& args = {});
// The build tree's bin directory.
std::string bin_dir();

// Children started for one test, all with FZM_DOMAIN set; stopped and
// reaped when the group is destroyed, whatever happened in the test.
class ProcessGroup {
 public:
  explicit ProcessGroup(int domain_id);
  ~ProcessGroup();
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  // Starts `argv`; output goes to the test's own stdout/stderr unless
  // `output` says otherwise (kPipe to read it).
  process::Child& start(const std::string& name, std::vector<std::string> argv,
                        std::map<std::string, std::string> env = {},
                        process::Output output = process::Output::kInherit);
  process::Child& get(const std::string& name);
  // SIGTERM each child's group, `grace` to end, then SIGKILL. Returns how
  // each ended, by name.
  std::map<std::string, process::ExitStatus> stop_all(std::chrono::milliseconds grace = 3000ms);

 private:
  int domain_id_;
  std::vector<std::pair<std::string, std::unique_ptr<process::Child>>> children_;
};

// Polls `condition` until it holds or `timeout` passes. True if it held.
bool wait_until(const std::function<bool()>& condition, std::chrono::milliseconds timeout,
                std::chrono::milliseconds poll = 10ms);

// Reads lines from a piped child's stdout until one equals `line` or the
// timeout passes (lines read are appended to `seen` if given).
bool wait_for_line(process::Child& child, const std::string& line, std::chrono::milliseconds timeout,
                   std::vector<std::string>* seen = nullptr);

// Reads lines from a piped child's stderr (its log) until one contains
// `text` or the timeout passes (lines read are appended to `seen` if given).
bool wait_for_log(process::Child& child, const std::string& text, std::chrono::milliseconds timeout,
                  std::vector<std::string>* seen = nullptr);

}  // namespace fzm::testing
