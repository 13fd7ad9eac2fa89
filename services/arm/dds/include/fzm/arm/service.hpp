#pragma once
/// @file
/// fzm-arm as an fzm::app::Service: options, parameter loading, the node.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "fzm/app/service.hpp"
#include "fzm/arm/node.hpp"

namespace fzm::arm {

class ArmService : public app::Service {
 public:
  void add_options(CLI::App& app) override;
  void configure(app::ServiceContext& context) override;
  int run(app::ServiceContext& context) override;
  void cleanup() override;

 private:
  std::string config_file_;
  std::vector<std::string> arms_;
  bool no_propagation_ = false;
  bool exit_on_clock_end_ = false;
  double peer_timeout_s_ = 1.5;
  double peer_exit_after_s_ = 5.0;
  std::unique_ptr<ArmFactory> factory_;
  std::unique_ptr<ArmNode> node_;
};

}  // namespace fzm::arm
