#include "fzm/arm/service.hpp"
#include "fzm/app/peer_options.hpp"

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
  app.add_option("--distal-rules", distal_rules_,
                 "proximal units' rule form: one_input, conjunctive or conjunctive_as_own (overrides the "
                 "file's distal_rules)")
      ->check(CLI::IsMember({"one_input", "conjunctive", "conjunctive_as_own"}));
  app::add_peer_options(app, peer_, "clock, state, proximity, heartbeat",
                        "every arm is reported ARM_STOPPED");
}

void ArmService::configure(app::ServiceContext& context) {
  const std::filesystem::path file =
      config_file_.empty() ? default_params_file() : std::filesystem::path(config_file_);
  try {
    ArmParams params = load_params(file);
    if (no_propagation_) params.propagation = false;
    if (!distal_rules_.empty())
      params.distal_rules = distal_rules_ == "conjunctive"          ? DistalRules::kConjunctive
                            : distal_rules_ == "conjunctive_as_own" ? DistalRules::kConjunctiveAsOwn
                                                                    : DistalRules::kOneInput;
    factory_ = std::make_unique<ArmFactory>(std::move(params));
  } catch (const ParamError& e) {
    throw app::ConfigError(e.what());
  }
  const ArmParams& p = factory_->params();
  spdlog::info("{} link units from {}; propagation {}; distal rules {}; input deadline {:.2f} s",
               factory_->links(), p.source, p.propagation ? "on" : "off", to_string(p.distal_rules),
               p.input_deadline_s);
  NodeOptions options;
  options.arms = std::set<std::string>(arms_.begin(), arms_.end());
  options.exit_on_clock_end = peer_.exit_on_clock_end;
  options.peer_timeout_s = peer_.timeout_s;
  options.peer_exit_after_s = peer_.exit_after_or_timeout_s();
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
