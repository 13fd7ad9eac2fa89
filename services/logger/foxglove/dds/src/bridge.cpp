#include "fzm/logger/foxglove/bridge.hpp"

#include <chrono>
#include <cmath>
#include <fstream>

#include <spdlog/spdlog.h>

#include "fzm/logger/contracts.hpp"

namespace fzm::logger::foxglove {

namespace {

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

void BridgeService::add_options(CLI::App& app) {
  app.add_option("--address", settings_.address,
                 "address to listen on; the default serves this host only. Another address (0.0.0.0: every "
                 "interface) lets anyone who reaches it read every topic, with no authentication or "
                 "encryption (docs/foxglove.md)")
      ->capture_default_str();
  app.add_option("--port", settings_.port, "TCP port (0: any free port; see --port-file)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  app.add_option("--port-file", settings_.port_file, "write the bound port to this file once listening");
  app.add_option("--scenario", settings_.world,
                 "scenario or world file whose walls the scene shows (no topic carries the walls)");
  app.add_option("--client-queue-mb", settings_.client_queue_mb,
                 "unsent data per client beyond which its samples are dropped (counted)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

void BridgeService::configure(app::ServiceContext& context) {
  std::vector<Wall> walls;
  if (!settings_.world.empty()) {
    try {
      walls = load_walls(settings_.world);
    } catch (const std::runtime_error& e) {
      throw app::ConfigError(std::string("--scenario: ") + e.what());
    }
  }
  scene_ = Scene(std::move(walls));
  for (const auto& t : catalogue_topics()) topics_.push_back(t.info);
  table_ = channel_table(topics_, types_for(topics_));
  ServerOptions options;
  options.address = settings_.address;
  options.port = static_cast<std::uint16_t>(settings_.port);
  options.name = context.participant.name();
  options.session_id = std::to_string(wall_ns());
  options.metadata = {{"domain", std::to_string(context.participant.domain_id())}};
  options.client_queue_bytes = static_cast<std::size_t>(std::llround(settings_.client_queue_mb * 1e6));
  const auto scene_channel = table_.scene, scan_channel = table_.scan;
  try {
    server_ = std::make_unique<Server>(
        options, table_.channels,
        [this, scene_channel, scan_channel](std::uint32_t channel) -> std::optional<std::string> {
          std::lock_guard lock(scene_mutex_);
          if (channel == scene_channel) return scene_.full_scene_json(wall_ns());
          if (channel == scan_channel && scene_.has_scan()) return scene_.scan_json(wall_ns());
          return std::nullopt;
        });
  } catch (const ServerError& e) {
    throw app::ConfigError(e.what());
  }
  for (std::size_t i = 0; i < topics_.size(); ++i) {
    readers_.push_back(std::make_unique<RawReader>(
        context.participant, topics_[i], recording_qos(topics_[i]),
        [this, i](std::vector<std::uint8_t>&& bytes, const dds::SampleMeta& meta) {
          on_sample(i, std::move(bytes), meta);
        }));
  }
}

void BridgeService::on_sample(std::size_t topic, std::vector<std::uint8_t>&& bytes,
                              const dds::SampleMeta& meta) {
  // A DDS listener: nothing may escape it.
  try {
    const auto stamp = meta.reception_timestamp_ns > 0 ? meta.reception_timestamp_ns : wall_ns();
    const auto& info = topics_[topic];
    if (Scene::wants(info.name)) {
      const auto decoded = decode_cdr(contract_registry(), info.type_name, bytes.data(), bytes.size());
      if (decoded) {
        std::lock_guard lock(scene_mutex_);
        const auto changed = scene_.update(info.name, *decoded.value);
        if (!changed.entities.empty() && server_->has_subscribers(table_.scene))
          server_->publish(
              table_.scene, static_cast<std::uint64_t>(stamp),
              std::make_shared<const std::string>(scene_.scene_update_json(changed.entities, stamp)));
        if (changed.scan && server_->has_subscribers(table_.scan))
          server_->publish(table_.scan, static_cast<std::uint64_t>(stamp),
                           std::make_shared<const std::string>(scene_.scan_json(stamp)));
      } else {
        spdlog::warn("{}: undecodable sample ({})", info.name, decoded.error);
      }
    }
    const auto channel = ChannelTable::topic_channel(topic);
    if (server_->has_subscribers(channel))
      server_->publish(channel, static_cast<std::uint64_t>(stamp),
                       std::make_shared<const std::string>(bytes.begin(), bytes.end()));
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", topics_[topic].name, e.what());
  }
}

int BridgeService::run(app::ServiceContext& context) {
  server_->start();
  const auto port = server_->port();
  if (!settings_.port_file.empty()) {
    // Written whole under another name, then renamed: a reader never sees half a number.
    const auto tmp = settings_.port_file + ".tmp";
    std::ofstream(tmp) << port << "\n";
    if (std::rename(tmp.c_str(), settings_.port_file.c_str()) != 0) {
      spdlog::error("--port-file {}: cannot write it", settings_.port_file);
      return 1;
    }
  }
  spdlog::info("listening on ws://{}:{} ({} channels: {} topics, the scene and the scan)", settings_.address,
               port, table_.channels.size(), topics_.size());
  auto last = std::chrono::steady_clock::now();
  while (!context.shutdown.wait_for(std::chrono::milliseconds(200))) {
    if (std::chrono::steady_clock::now() - last >= std::chrono::seconds(10)) {
      last = std::chrono::steady_clock::now();
      const auto s = server_->stats();
      spdlog::info("{} clients, {} messages sent, {} dropped", s.clients, s.messages, s.dropped);
    }
  }
  const auto s = server_->stats();
  spdlog::info("stopping: {} clients served, {} messages sent, {} dropped", s.accepted, s.messages,
               s.dropped);
  return 0;
}

void BridgeService::cleanup() {
  readers_.clear();  // no callback runs after this
  if (server_) server_->stop();
  server_.reset();
}

}  // namespace fzm::logger::foxglove
