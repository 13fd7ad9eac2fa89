#pragma once
// fzm-planner as an fzm_app service: options, configuration, the run loop.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fzm/app/service.hpp"
#include "fzm/planner/params.hpp"
#include "node.hpp"

namespace fzm::planner {

class PlannerService : public app::Service {
 public:
  void add_options(CLI::App& app) override;
  void configure(app::ServiceContext& context) override;
  int run(app::ServiceContext& context) override;
  void cleanup() override { node_.reset(); }

 private:
  std::string map_file_;
  std::string level_ = "both";
  bool exit_on_clock_end_ = false;
  CLI::Option* lockstep_name_ = nullptr;
  std::string door_states_ = "world";
  std::string tracks_ = "on";
  std::string params_file_;  // --params; empty: the built-in defaults
  PlannerParams cli_;        // what the overriding options parse into
  std::vector<std::function<void(PlannerParams&)>> overrides_;
  NodeOptions options_;
  std::unique_ptr<PlannerNode> node_;
};

}  // namespace fzm::planner
