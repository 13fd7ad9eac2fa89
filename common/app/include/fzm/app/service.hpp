#pragma once
// The one process skeleton every fzm service uses (Fast DDS's Application
// with run()/stop(), Nav2's configure/activate split):
//
//   int main(int argc, char** argv) {
//     fzm::nav::NavigatorService service;
//     return fzm::app::run_service(argc, argv, {"fzm-navigator", "Fuzzy local navigator"}, service);
//   }
//
// run_service parses the common options (--domain, --profile, --log-level,
// --name) and the service's own, blocks SIGINT/SIGTERM before any thread
// exists, creates the participant through the project's factory, publishes
// heartbeats (STARTING -> READY -> RUNNING -> STOPPING), calls configure()
// then run(), and turns exceptions into exit codes:
//   0 done (also when a shutdown request cut configure() short: Interrupted),
//   1 runtime failure, 2 bad usage or configuration.

#include <optional>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "fzm/app/heartbeat.hpp"
#include "fzm/app/shutdown.hpp"
#include "fzm/config/error.hpp"
#include "fzm/dds/participant.hpp"

namespace fzm::app {

// Bad configuration or input at start-up: names the file/field at fault.
// One of the project's config::ConfigError (a whole message, no parts);
// run_service turns it into exit status 2.
class ConfigError : public config::ConfigError {
 public:
  explicit ConfigError(const std::string& message) : config::ConfigError(message) {}
};

// configure() gave up because shutdown was requested meanwhile (a signal
// during a long start-up): not a failure; run_service skips run() and exits 0.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ServiceContext {
  dds::Participant& participant;
  ShutdownSignal& shutdown;
  HeartbeatPublisher& heartbeat;
};

class Service {
 public:
  virtual ~Service() = default;
  // Declares the service's own options (stored in the service's members).
  virtual void add_options(CLI::App& /*app*/) {}
  // Validates parameters and creates DDS entities; throws ConfigError.
  virtual void configure(ServiceContext& context) = 0;
  // Runs until context.shutdown is requested (or the work ends); exit code.
  virtual int run(ServiceContext& context) = 0;
  // Destroys DDS entities before the participant goes. Called after run(),
  // also when configure() or run() threw.
  virtual void cleanup() {}
};

struct ServiceInfo {
  std::string name;         // "fzm-navigator": heartbeat name and log prefix
  std::string description;  // one line for --help
};

// Options every process understands; also used by tools that are not services.
struct CommonOptions {
  std::optional<int> domain;
  std::string profile_file;
  std::string profile_name;
  std::string log_level = "info";
  std::string instance_name;  // overrides ServiceInfo::name in heartbeats
};
void add_common_options(CLI::App& app, CommonOptions& options);
// Applies --log-level; throws ConfigError on an unknown level.
void apply_logging(const CommonOptions& options, const std::string& name);
dds::ParticipantOptions participant_options(const CommonOptions& options, const std::string& name);

int run_service(int argc, const char* const* argv, const ServiceInfo& info, Service& service);

}  // namespace fzm::app
