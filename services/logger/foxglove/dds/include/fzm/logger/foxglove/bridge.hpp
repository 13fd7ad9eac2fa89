#pragma once
// fzm-foxglove as a process: a raw reader on every catalogue topic (the
// logger's RawReader, reliable keep-all as the logger reads) forwards each
// sample's serialized CDR, unchanged, to the Foxglove clients subscribed to
// its channel, and feeds the scene (scene.hpp), whose updates go out on the
// scene channels. A live run and `fzm replay` look the same to it: both are
// samples on the catalogue's topics. docs/foxglove.md.
//
// It reports on fzm/logger/status under its --name, as fzm-logger does, so
// fzm-sim can await it (fzm-sim --await-logger NAME, fzm run --await NAME):
// `ready` once its readers have matched the awaited writers
// (--await-writers, --await-heartbeats, meant as fzm-logger's) and
// --ready-when-clients WebSocket clients are subscribed to every channel.

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "fzm/app/service.hpp"
#include "fzm/dds/topics.hpp"
#include "fzm/logger/endpoints.hpp"
#include "fzm/logger/foxglove/channels.hpp"
#include "fzm/logger/foxglove/scene.hpp"
#include "fzm/logger/foxglove/server.hpp"
#include "fzm/logger/select.hpp"

namespace fzm::logger::foxglove {

struct BridgeSettings {
  std::string address = "127.0.0.1";
  int port = 8765;
  std::string port_file;  // written with the bound port once listening (for --port 0)
  std::string world;      // scenario or world file whose walls the scene shows
  double client_queue_mb = 32.0;
  // Readiness (fzm/logger/status `ready`), as fzm-logger's options mean it:
  std::vector<std::string> await_writers;  // "TOPIC=N": the reader of TOPIC has matched N writers
  int await_heartbeats = 0;                // heartbeats from this many processes have arrived
  int ready_when_clients = 0;              // this many clients are subscribed to every channel
};

class BridgeService : public app::Service {
 public:
  void add_options(CLI::App& app) override;
  void configure(app::ServiceContext& context) override;
  int run(app::ServiceContext& context) override;
  void cleanup() override;

 private:
  void notify();      // a reader has data (a middleware thread)
  void drain_loop();  // drain_thread_: takes every reader's samples, sends them on
  void on_sample(Sample& sample);
  // What readiness still lacks ("" when ready).
  std::string still_waiting() const;
  void publish_status(bool ready);

  BridgeSettings settings_;
  std::string name_;  // the participant's: the status's name
  ChannelTable table_;
  std::vector<TopicInfo> topics_;
  std::unique_ptr<Server> server_;
  std::mutex scene_mutex_;  // the drain thread and the server's I/O thread (a first message)
  Scene scene_;             // guarded by scene_mutex_
  std::vector<std::unique_ptr<RawReader>> readers_;
  std::unique_ptr<dds::Writer<msg::LoggerStatus>> status_writer_;
  std::vector<AwaitedWriters> awaited_;
  std::vector<std::string> topic_names_;                // as topics_, for the awaited writers
  std::unique_ptr<std::atomic<std::uint64_t>[]> read_;  // samples read per topic (drain thread)
  std::unique_ptr<std::atomic<std::uint64_t>[]> lost_;  // DDS sample-lost total per topic (listeners)
  std::thread drain_thread_;
  std::atomic<bool> pending_{false};
  std::mutex wake_mutex_;
  std::condition_variable wake_cv_;
  bool stopping_ = false;  // guarded by wake_mutex_
  mutable std::mutex heard_mutex_;
  std::set<dds::GuidPrefix> heartbeats_heard_;  // guarded by heard_mutex_
};

}  // namespace fzm::logger::foxglove
