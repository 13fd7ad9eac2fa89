#include "fzm/arm/service.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "fzm/app/params_option.hpp"

namespace fzm::arm {

void ArmService::add_options(CLI::App& app) {
  app.add_option("--params", config_file_,
                 "parameter file (default: " + default_params_file().string() + ")");
  // The name every service uses is --params; fzm-arm said --config before.
  app.add_option("--config", config_file_, "deprecated alias of --params")
      ->group("Deprecated")
      ->each([](const std::string&) { spdlog::warn("fzm-arm: --config is deprecated, use --params"); });
  app::add_list_params_option(app, param_list);
  app.add_option("--arm", arms_, "serve only this arm id (repeatable; default: every arm)");
  app.add_flag("--no-propagation", no_propagation_,
               "do not feed distal links' distances to proximal units (overrides the file)");
  app.add_flag("--exit-on-clock-end", exit_on_clock_end_,
               "exit when fzm/sim/clock reports running = false (the end of a simulated run), or with "
               "status 3 when fzm-sim stays silent for --peer-exit-after");
  app.add_option("--peer-timeout", peer_timeout_s_,
                 "wall-clock seconds without anything from fzm-sim (clock, state, proximity, heartbeat) "
                 "before every arm is reported ARM_STOPPED, with the reason on fzm/system/safety_event")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--peer-exit-after", peer_exit_after_s_,
                 "with --exit-on-clock-end: exit (status 3) after this many seconds of fzm-sim's silence")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

void ArmService::configure(app::ServiceContext& context) {
  const std::filesystem::path file =
      config_file_.empty() ? default_params_file() : std::filesystem::path(config_file_);
  try {
    ArmParams params = load_params(file);
    if (no_propagation_) params.propagation = false;
    factory_ = std::make_unique<ArmFactory>(std::move(params));
  } catch (const ParamError& e) {
    throw app::ConfigError(e.what());
  }
  const ArmParams& p = factory_->params();
  spdlog::info("{} link units from {}; propagation {}; input deadline {:.2f} s", factory_->links(), p.source,
               p.propagation ? "on" : "off", p.input_deadline_s);
  NodeOptions options;
  options.arms = std::set<std::string>(arms_.begin(), arms_.end());
  options.exit_on_clock_end = exit_on_clock_end_;
  options.peer_timeout_s = peer_timeout_s_;
  options.peer_exit_after_s = std::max(peer_exit_after_s_, peer_timeout_s_);
  node_ = std::make_unique<ArmNode>(context.participant, *factory_, std::move(options), &context.shutdown);
}

int ArmService::run(app::ServiceContext& context) {
  context.shutdown.wait();
  const NodeCounters& c = node_->counters();
  spdlog::info(
      "answered {} steps, {} zero commands for late inputs, {} input errors, fzm-sim lost {} time(s)",
      c.steps.load(), c.stopped.load(), c.errors.load(), c.peer_lost.load());
  return node_->exit_code();
}

void ArmService::cleanup() {
  node_.reset();
  factory_.reset();
}

}  // namespace fzm::arm
