#pragma once
// A deployment file (deploy/*.yaml): the processes `fzm launch` starts, with
// their command, arguments, environment, DDS domain and profile, the host
// each runs on, whether each is required, and a restart policy. The format is documented in
// docs/launch.md. Parsing checks everything before anything starts: an
// unknown key, a missing command, a bad policy or value is a DeploymentError
// naming the file, the line and the field.

#include <chrono>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "fzm/config/error.hpp"

namespace fzm::launcher {

// Largest DDS domain id the project uses (fzm::dds::kMaxDomainId; the launch
// command checks the two are equal, this library does not link DDS).
inline constexpr int kMaxDomainId = 232;

class DeploymentError : public config::ConfigError {
 public:
  using ConfigError::ConfigError;
};

enum class RestartKind { kNever, kOnFailure };

struct RestartPolicy {
  RestartKind kind = RestartKind::kNever;
  int limit = 3;                                 // restarts allowed in the launcher's life
  std::chrono::milliseconds backoff{500};        // before the first restart
  double backoff_factor = 2.0;                   // each further restart waits this much longer
  std::chrono::milliseconds backoff_max{10000};  // cap of the wait

  // The wait before restart number `n` (1-based): backoff * factor^(n-1), capped.
  std::chrono::milliseconds delay(int n) const;
};

const char* to_string(RestartKind kind);

struct ProcessSpec {
  std::string name;
  std::string command;     // as written (after ${VAR} expansion)
  std::string executable;  // resolved path that is executed
  std::vector<std::string> args;
  std::map<std::string, std::string> env;  // file-wide env, then the process's own
  int domain = 0;
  std::string profile;   // absolute path of a Fast DDS XML profile, or empty
  bool required = true;  // its end stops the deployment
  bool service = true;   // an fzm_app process: gets --profile, sends heartbeats
  RestartPolicy restart;
  std::chrono::milliseconds stop_grace{3000};      // SIGTERM -> SIGKILL
  std::chrono::milliseconds heartbeat_timeout{0};  // 0: heartbeats only reported
  std::string working_dir;                         // empty: the launcher's
  std::string host;  // `host:`: the launcher (fzm launch --host) that runs it; empty: none named
  int line = 0;      // where the entry starts in the file

  // Where the process's output goes. Deployment files: "[name] " prefixed
  // lines on the launcher's stdout/stderr. `fzm run` builds specs with one
  // log file per process, or (-v) lets them write to its terminal.
  enum class Output { kPrefixed, kFile, kInherit };
  Output output = Output::kPrefixed;
  std::string log_file;  // for Output::kFile: stdout and stderr appended here

  // What is executed: executable, then `--profile FILE` for a service with a
  // profile, then args.
  std::vector<std::string> argv() const;
  // Added to the launcher's environment: env, FZM_DOMAIN, FZM_PROFILE (when
  // a profile is set) and FZM_LAUNCH_NAME.
  std::map<std::string, std::string> environment() const;
};

struct Deployment {
  std::string file;
  std::string name;
  std::vector<ProcessSpec> processes;
  // The hosts the file's processes name (`host:`), in the order they first
  // appear; empty when the file names none (then it runs on any host).
  std::vector<std::string> hosts;
  // After select_host: the host whose processes `processes` holds (empty:
  // all of the file's), and how many processes the whole file has.
  std::string host;
  std::size_t file_processes = 0;
  // A process that cannot be started (exec failed) stops the deployment as a
  // required failure would, required or not. Not a file key: `fzm run` sets
  // it, since a run missing one of its processes would only wait and fail.
  bool start_failure_stops = false;
};

struct ParseOptions {
  // Domain of processes and files that do not name one.
  int default_domain = 0;
  // Looks up ${VAR} references; default: the process environment.
  std::function<std::optional<std::string>(const std::string&)> getenv;
  // Resolves a command without '/' to an executable path; default: the
  // directory of the running program, then $PATH.
  std::function<std::optional<std::string>(const std::string&)> find_executable;
  // Checks that a path names an executable file; default: access(X_OK).
  std::function<bool(const std::string&)> is_executable;
  // Checks that a path names a readable file; default: access(R_OK).
  std::function<bool(const std::string&)> is_readable;
};

// Parses `text` as the content of deployment file `file` (used in messages
// and to resolve relative paths). Throws DeploymentError.
Deployment parse_deployment(std::string_view text, const std::string& file, const ParseOptions& options = {});
// Reads and parses a deployment file. Throws DeploymentError.
Deployment load_deployment(const std::string& file, const ParseOptions& options = {});

// Which processes this host's launcher runs (`fzm launch [--check] [--host
// NAME]`, docs/launch.md "Hosts"). `option` is --host (empty: not given),
// `fzm_host` is $FZM_HOST (empty: unset), its default. For a file that
// names hosts: the chosen host's processes; an unknown name is an error
// listing the file's hosts; no host at all is an error unless `check` (then
// the whole file, every process with its host). For a file that names none:
// every process; --host is an error there, $FZM_HOST is ignored (it is a
// default for files that use hosts). Throws DeploymentError (field "--host").
Deployment select_host(Deployment deployment, const std::string& option, const std::string& fzm_host,
                       bool check);

// Expands ${NAME} and ${NAME:-default} from `getenv`; "$$" is a literal '$'.
// Throws std::invalid_argument for an undefined variable or a bad reference.
std::string expand_variables(std::string_view text,
                             const std::function<std::optional<std::string>(const std::string&)>& getenv);

}  // namespace fzm::launcher

namespace fzm::launcher {
// What `fzm launch --check` prints: the hosts (if the file names any), then
// one block per process, its host, argv, domain, profile, required and
// restart policy.
std::string describe_deployment(const Deployment& deployment);
}  // namespace fzm::launcher
