#pragma once
// fzm-foxglove as a process: a raw reader on every catalogue topic (the
// logger's RawReader, reliable keep-all as the logger reads) forwards each
// sample's serialized CDR, unchanged, to the Foxglove clients subscribed to
// its channel, and feeds the scene (scene.hpp), whose updates go out on the
// scene channels. A live run and `fzm replay` look the same to it: both are
// samples on the catalogue's topics. docs/foxglove.md.

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "fzm/app/service.hpp"
#include "fzm/logger/endpoints.hpp"
#include "fzm/logger/foxglove/channels.hpp"
#include "fzm/logger/foxglove/scene.hpp"
#include "fzm/logger/foxglove/server.hpp"

namespace fzm::logger::foxglove {

struct BridgeSettings {
  std::string address = "127.0.0.1";
  int port = 8765;
  std::string port_file;  // written with the bound port once listening (for --port 0)
  std::string world;      // scenario or world file whose walls the scene shows
  double client_queue_mb = 32.0;
};

class BridgeService : public app::Service {
 public:
  void add_options(CLI::App& app) override;
  void configure(app::ServiceContext& context) override;
  int run(app::ServiceContext& context) override;
  void cleanup() override;

 private:
  void on_sample(std::size_t topic, std::vector<std::uint8_t>&& bytes, const dds::SampleMeta& meta);

  BridgeSettings settings_;
  ChannelTable table_;
  std::vector<TopicInfo> topics_;
  std::unique_ptr<Server> server_;
  std::mutex scene_mutex_;  // the readers' callbacks run on middleware threads
  Scene scene_;             // guarded by scene_mutex_
  std::vector<std::unique_ptr<RawReader>> readers_;
};

}  // namespace fzm::logger::foxglove
