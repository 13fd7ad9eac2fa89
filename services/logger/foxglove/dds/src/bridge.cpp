#include "fzm/logger/foxglove/bridge.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>

#include <spdlog/spdlog.h>

#include "fzm/logger/contracts.hpp"
#include "fzm/logger/foxglove/web.hpp"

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
  app.add_option("--await-writers", settings_.await_writers,
                 "TOPIC=N: report ready (fzm/logger/status, under --name) only once the reader of TOPIC has "
                 "matched N writers (repeatable; as fzm-logger's, docs/logger.md)");
  app.add_option("--await-heartbeats", settings_.await_heartbeats,
                 "report ready only once heartbeats from this many processes have arrived (as fzm-logger's)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--ready-when-clients", settings_.ready_when_clients,
                 "report ready only while this many WebSocket clients are subscribed to every channel, so "
                 "fzm-sim --await-logger NAME (fzm run --await NAME) starts once they see everything")
      ->check(CLI::NonNegativeNumber);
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
  for (const auto& t : catalogue_topics()) {
    topics_.push_back(t.info);
    topic_names_.push_back(t.info.name);
  }
  try {
    awaited_ = parse_awaited_writers(settings_.await_writers, topic_names_);
  } catch (const std::invalid_argument& e) {
    throw app::ConfigError(e.what());
  }
  read_ = std::make_unique<std::atomic<std::uint64_t>[]>(topics_.size());
  table_ = channel_table(topics_, types_for(topics_));
  ServerOptions options;
  options.address = settings_.address;
  options.port = static_cast<std::uint16_t>(settings_.port);
  options.name = context.participant.name();
  name_ = context.participant.name();
  options.session_id = std::to_string(wall_ns());
  options.metadata = {{"domain", std::to_string(context.participant.domain_id())}};
  options.client_queue_bytes = static_cast<std::size_t>(std::llround(settings_.client_queue_mb * 1e6));
  for (const auto& f : web_files())
    options.files[std::string(f.path)] = {std::string(f.content_type), std::string(f.body)};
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
  // Before the raw readers: this process then owns the generated type of
  // the status topic, and reads its own status through it (as fzm-logger).
  // A secured deployment whose permissions do not let the bridge write it
  // (the logger role does) gets a bridge nobody can await, unless asked to.
  try {
    status_writer_ =
        std::make_unique<dds::Writer<msg::LoggerStatus>>(context.participant, dds::topics::kLoggerStatus);
  } catch (const std::exception& e) {
    if (!settings_.await_writers.empty() || settings_.await_heartbeats > 0 ||
        settings_.ready_when_clients > 0)
      throw app::ConfigError(std::string("cannot write fzm/logger/status, which readiness is reported on: ") +
                             e.what());
    spdlog::warn("cannot write fzm/logger/status ({}): fzm-sim cannot await this bridge", e.what());
  }
  // The readers only say that data came (Drain, as the recorder's): the
  // samples are taken, decoded and sent by the bridge's own thread
  // (drain_loop), so the middleware's receive thread never waits on the
  // scene or a socket. A listener that did (the first bridge's) fell behind
  // under load, and the stream topics' writers, which keep one sample,
  // replaced steps it had not yet received. The heartbeat reader comes last,
  // so a heartbeat heard from a process shows it had matched every other
  // reader here (as fzm-logger's --await-heartbeats; docs/logger.md).
  readers_.resize(topics_.size());
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < topics_.size(); ++i)
    if (topics_[i].name != dds::topics::kHeartbeat.spec.name) order.push_back(i);
  for (std::size_t i = 0; i < topics_.size(); ++i)
    if (topics_[i].name == dds::topics::kHeartbeat.spec.name) order.push_back(i);
  lost_ = std::make_unique<std::atomic<std::uint64_t>[]>(topics_.size());
  for (const auto i : order) {
    dds::EndpointOptions endpoint;
    // Said once per topic (the count goes on fzm/logger/status): a client
    // then misses samples, and the cause is upstream of the bridge.
    endpoint.hooks.on_sample_lost = [this, i](std::uint64_t total) {
      if (lost_[i].exchange(total) == 0 && total > 0)
        spdlog::warn(
            "{}: DDS lost {} sample(s) before this bridge read them (a writer replaced them); clients "
            "miss them",
            topics_[i].name, total);
    };
    readers_[i] = std::make_unique<RawReader>(context.participant, topics_[i], recording_qos(topics_[i]),
                                              RawReader::Drain{[this] { notify(); }}, std::move(endpoint));
  }
}

void BridgeService::notify() {
  // Only the first arrival after a drain began takes the lock.
  if (pending_.exchange(true, std::memory_order_acq_rel)) return;
  { std::lock_guard lock(wake_mutex_); }
  wake_cv_.notify_one();
}

void BridgeService::drain_loop() {
  std::vector<Sample> batch;
  for (;;) {
    {
      std::unique_lock lock(wake_mutex_);
      // The timeout only bounds a missed wake-up; arrivals notify.
      wake_cv_.wait_for(lock, std::chrono::milliseconds(50),
                        [&] { return stopping_ || pending_.load(std::memory_order_acquire); });
      if (stopping_) return;
    }
    pending_.store(false, std::memory_order_release);
    std::size_t with_data = 0;
    for (std::uint32_t i = 0; i < readers_.size(); ++i) with_data += readers_[i]->drain(i, batch) > 0;
    // Each reader's run is in reception order; merge the runs (stable: a
    // writer's samples keep their order).
    if (with_data > 1)
      std::stable_sort(batch.begin(), batch.end(),
                       [](const Sample& a, const Sample& b) { return a.log_time_ns < b.log_time_ns; });
    for (auto& s : batch) on_sample(s);
    batch.clear();
  }
}

void BridgeService::on_sample(Sample& sample) {
  // The drain thread's: nothing may escape it.
  const auto topic = sample.topic;
  const auto& bytes = sample.data;
  try {
    const auto stamp = sample.log_time_ns > 0 ? sample.log_time_ns : wall_ns();
    const auto& info = topics_[topic];
    ++read_[topic];
    if (info.name == dds::topics::kHeartbeat.spec.name) {
      dds::GuidPrefix p{};
      std::copy_n(sample.writer_guid.begin(), p.size(), p.begin());
      std::lock_guard lock(heard_mutex_);
      heartbeats_heard_.insert(p);
    }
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
    sample.data = {};
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", topics_[topic].name, e.what());
  }
}

std::string BridgeService::still_waiting() const {
  std::vector<std::size_t> matched;
  for (const auto& r : readers_) matched.push_back(r->matched());
  auto out = still_awaited(awaited_, topic_names_, matched);
  auto add = [&out](const std::string& what) { out += (out.empty() ? "" : ", ") + what; };
  const auto wanted = static_cast<std::size_t>(settings_.await_heartbeats);
  std::size_t heard = 0;
  {
    std::lock_guard lock(heard_mutex_);
    heard = heartbeats_heard_.size();
  }
  if (heard < wanted)
    add("heartbeats from " + std::to_string(heard) + " of " + std::to_string(wanted) + " processes");
  const auto clients = server_->stats().complete;
  if (clients < static_cast<std::uint64_t>(settings_.ready_when_clients))
    add(std::to_string(clients) + " of " + std::to_string(settings_.ready_when_clients) +
        " clients subscribed to every channel");
  return out;
}

// The logger's status message, filled as a bridge means it: `committed`
// counts the samples read from DDS (each forwarded to the clients
// subscribed to it), `lost` the samples DDS reports lost, as the logger's;
// `file` is empty (nothing is stored).
void BridgeService::publish_status(bool ready) {
  if (!status_writer_) return;
  msg::LoggerStatus status;
  status.name(name_);
  status.label("fzm-foxglove ws://" + settings_.address + ":" + std::to_string(server_->port()));
  status.stamp_ns(wall_ns());
  status.ready(ready);
  std::uint64_t total = 0, lost = 0;
  status.topics().resize(topics_.size());
  for (std::size_t i = 0; i < topics_.size(); ++i) {
    auto& t = status.topics()[i];
    t.topic(topics_[i].name);
    t.samples(read_[i]);
    t.writers(static_cast<std::uint32_t>(readers_[i]->matched()));
    t.lost(lost_[i]);
    total += read_[i];
    lost += lost_[i];
  }
  status.committed(total);
  status.lost(lost);
  status_writer_->write(status);
}

int BridgeService::run(app::ServiceContext& context) {
  server_->start();
  drain_thread_ = std::thread([this] { drain_loop(); });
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
  // Readiness is checked every 10 ms and the status goes out the moment it
  // changes, so fzm-sim (--await-logger) starts at once; else once a second.
  const auto start = std::chrono::steady_clock::now();
  auto last = start, last_status = start;
  bool ready = still_waiting().empty();
  publish_status(ready);
  while (!context.shutdown.wait_for(std::chrono::milliseconds(10))) {
    const auto now = std::chrono::steady_clock::now();
    const auto waiting = still_waiting();
    if (waiting.empty() != ready) {
      ready = waiting.empty();
      if (ready)
        spdlog::info("ready after {:.3f} s", std::chrono::duration<double>(now - start).count());
      else
        spdlog::info("not ready: waiting for {}", waiting);
      publish_status(ready);
      last_status = now;
    } else if (now - last_status >= std::chrono::seconds(1)) {
      publish_status(ready);
      last_status = now;
    }
    if (now - last >= std::chrono::seconds(10)) {
      last = now;
      const auto s = server_->stats();
      spdlog::info("{} clients, {} messages sent, {} dropped{}{}", s.clients, s.messages, s.dropped,
                   ready ? "" : "; not ready: waiting for ", ready ? "" : waiting);
    }
  }
  publish_status(false);  // stopping: not a bridge to wait for any more
  const auto s = server_->stats();
  spdlog::info("stopping: {} clients served, {} messages sent, {} dropped", s.accepted, s.messages,
               s.dropped);
  return 0;
}

void BridgeService::cleanup() {
  if (drain_thread_.joinable()) {
    {
      std::lock_guard lock(wake_mutex_);
      stopping_ = true;
    }
    wake_cv_.notify_one();
    drain_thread_.join();
  }
  readers_.clear();  // no notification comes after this
  status_writer_.reset();
  if (server_) server_->stop();
  server_.reset();
}

}  // namespace fzm::logger::foxglove
