#include "fzm/app/service.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

namespace fzm::app {

void add_common_options(CLI::App& app, CommonOptions& options) {
  app.add_option("--domain", options.domain, "DDS domain id (default: $FZM_DOMAIN, else 0)")
      ->check(CLI::Range(0, dds::kMaxDomainId));
  app.add_option("--profile", options.profile_file,
                 "Fast DDS XML profile file to use instead of the built-in loopback transport")
      ->check(CLI::ExistingFile);
  app.add_option("--profile-name", options.profile_name,
                 "participant profile in --profile (default: its default)");
  app.add_option("--log-level", options.log_level, "trace, debug, info, warn, error, critical or off")
      ->capture_default_str();
  app.add_option("--name", options.instance_name, "instance name reported in heartbeats");
}

void apply_logging(const CommonOptions& options, const std::string& name) {
  const auto level = spdlog::level::from_str(options.log_level);
  if (level == spdlog::level::off && options.log_level != "off") {
    throw ConfigError("--log-level: unknown level '" + options.log_level + "'");
  }
  auto logger = spdlog::stderr_color_mt(name);
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  logger->set_level(level);
  spdlog::set_default_logger(logger);
}

dds::ParticipantOptions participant_options(const CommonOptions& options, const std::string& name) {
  dds::ParticipantOptions p;
  p.domain_id = options.domain;
  p.name = name;
  p.profile_file = options.profile_file;
  p.profile_name = options.profile_name;
  return p;
}

int run_service(int argc, const char* const* argv, const ServiceInfo& info, Service& service) {
  CLI::App app{info.description, info.name};
  CommonOptions common;
  add_common_options(app, common);
  service.add_options(app);
  CLI11_PARSE(app, argc, argv);
  const std::string name = common.instance_name.empty() ? info.name : common.instance_name;

  // Before any thread exists, so every thread inherits the blocked mask.
  ShutdownSignal shutdown;
  try {
    apply_logging(common, name);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), e.what());
    return 2;
  }

  int code = 0;
  try {
    dds::Participant participant(participant_options(common, name));
    HeartbeatPublisher heartbeat(participant, name);
    ServiceContext context{participant, shutdown, heartbeat};
    try {
      service.configure(context);
      heartbeat.set_state(msg::SERVICE_READY);
      spdlog::info("ready on domain {}", participant.domain_id());
      heartbeat.set_state(msg::SERVICE_RUNNING);
      code = service.run(context);
      heartbeat.set_state(msg::SERVICE_STOPPING);
    } catch (const Interrupted& e) {
      spdlog::info("{}", e.what());
      heartbeat.set_state(msg::SERVICE_STOPPING);
    } catch (const ConfigError& e) {
      spdlog::error("configuration: {}", e.what());
      heartbeat.set_state(msg::SERVICE_ERROR, e.what());
      code = 2;
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
      heartbeat.set_state(msg::SERVICE_ERROR, e.what());
      code = 1;
    }
    service.cleanup();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    code = 1;
  }
  if (shutdown.requested() && shutdown.signal_number() != 0) {
    spdlog::info("stopped by signal {}", shutdown.signal_number());
  }
  return code;
}

}  // namespace fzm::app
