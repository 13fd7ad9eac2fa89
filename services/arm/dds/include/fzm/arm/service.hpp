#pragma once
/// @file
/// fzm-arm as an fzm::app::Service: options, parameter loading, the node.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "fzm/app/peer_options.hpp"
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
  std::string distal_rules_;  ///< "" = the file's
  app::PeerOptions peer_;
  std::unique_ptr<ArmFactory> factory_;
  std::unique_ptr<ArmNode> node_;
};

}  // namespace fzm::arm
