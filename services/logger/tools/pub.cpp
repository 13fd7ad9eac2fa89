// fzm-logger-pub: a load generator for the logger's tests and benchmark.
// Publishes --count samples on fzm/bench/ping (PingSample: seq 1..N, a
// payload whose bytes are (seq + i) mod 256) or fzm/mobile/scan (RangeScan
// of robot --id, or of --keys robots in turn), from a keep-all reliable
// writer so the writer itself never drops one, then waits until the readers
// have acknowledged everything. With --depth D, a keep-last writer instead
// (as the services write), which waits after each round of --keys samples
// until they are acknowledged, so none is replaced before it is delivered.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "fzm/app/service.hpp"
#include "fzm/dds/participant.hpp"
#include "fzm/dds/qos.hpp"

namespace {

std::int64_t monotonic_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// A keep-all reliable writer tuned for throughput: a deep history and a
// short heartbeat period, so acknowledgements free the history quickly
// (Fast DDS's default heartbeat period is 3 s; a full keep-all history
// would otherwise stall the writer until the next heartbeat). --history is
// the whole history of an unkeyed (ping) writer; a keyed (scan) writer keeps
// the factory's keep-all limits (fzm::dds::kKeepAllSamplesPerInstance per
// robot, kKeepAllMaxInstances robots): Fast DDS 2.9 refuses a keyed writer
// whose max_samples is below max_instances x max_samples_per_instance.
template <class T>
class FastWriter {
 public:
  FastWriter(fzm::dds::Participant& participant, const fzm::dds::Topic<T>& topic, std::int32_t history,
             int heartbeat_ms, int depth)
      : participant_(participant) {
    auto spec = topic.spec.qos;
    spec.depth = depth;
    using PubSub = typename fzm::dds::Topic<T>::PubSubType;
    const auto keyed = PubSub().m_isGetKeyDefined ? fzm::dds::Keyed::kYes : fzm::dds::Keyed::kNo;
    auto qos = fzm::dds::writer_qos(spec, keyed);
    qos.reliable_writer_qos().times.heartbeatPeriod =
        eprosima::fastrtps::Duration_t(0, static_cast<std::uint32_t>(heartbeat_ms) * 1'000'000u);
    if (depth == 0) {
      if (keyed == fzm::dds::Keyed::kNo) qos.resource_limits().max_samples = history;
      qos.resource_limits().allocated_samples = std::min(history, qos.resource_limits().max_samples);
    }
    qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(1, 0);
    writer_ = participant.publisher().create_datawriter(&participant.topic(topic), qos);
    if (writer_ == nullptr) throw fzm::dds::DdsError("cannot create writer");
  }
  ~FastWriter() { participant_.delete_writer(writer_); }
  FastWriter(const FastWriter&) = delete;
  FastWriter& operator=(const FastWriter&) = delete;

  bool wait_for_matched(std::size_t n, std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    while (writer_->get_publication_matched_status(status) ==
               eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK &&
           static_cast<std::size_t>(status.current_count) < n) {
      if (std::chrono::steady_clock::now() >= until) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }
  // A full history blocks, then times out (max_blocking_time 1 s): retry
  // until written, or until `give_up` has passed without a write succeeding
  // (a writer refusing the sample for good: an instance limit).
  bool write(const T& sample, const fzm::app::ShutdownSignal& shutdown, std::chrono::milliseconds give_up) {
    const auto until = std::chrono::steady_clock::now() + give_up;
    while (!writer_->write(const_cast<T*>(&sample))) {
      if (shutdown.requested() || std::chrono::steady_clock::now() >= until) return false;
    }
    return true;
  }
  eprosima::fastdds::dds::DataWriter& native() { return *writer_; }

 private:
  fzm::dds::Participant& participant_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Publishes a known sequence of samples (logger tests and benchmark)", "fzm-logger-pub"};
  fzm::app::CommonOptions common;
  fzm::app::add_common_options(app, common);
  std::string topic = "ping";
  std::uint64_t count = 1000;
  std::size_t payload = 40;
  double rate = 0;
  std::size_t readers = 1;
  double wait_s = 20;
  std::string id = "pub";
  std::int32_t history = 20000;
  int heartbeat_ms = 20;
  int depth = 0;
  std::uint32_t keys = 1;
  app.add_option("--heartbeat-ms", heartbeat_ms, "writer heartbeat period")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  app.add_option("--history", history, "writer history depth (samples)")
      ->capture_default_str()
      ->check(CLI::Range(1, 10'000'000));
  app.add_option("--topic", topic, "ping (fzm/bench/ping) or scan (fzm/mobile/scan)")
      ->check(CLI::IsMember({"ping", "scan"}))
      ->capture_default_str();
  app.add_option("--count", count, "samples to publish")->capture_default_str();
  app.add_option("--payload", payload, "ping payload bytes / scan ranges")->capture_default_str();
  app.add_option("--rate", rate, "samples per second (0: as fast as the readers take them)")
      ->capture_default_str();
  app.add_option("--readers", readers, "readers to wait for before publishing")->capture_default_str();
  app.add_option("--wait", wait_s, "seconds to wait for readers and for acknowledgements")
      ->capture_default_str();
  app.add_option("--id", id, "robot id (scan)")->capture_default_str();
  app.add_option(
         "--keys", keys,
         "robots (scan): with N > 1, sample k goes to robot <id><1 + (k-1) mod N> (keys of the topic)")
      ->capture_default_str()
      ->check(CLI::Range(1u, 100000u));
  app.add_option("--depth", depth,
                 "0: a keep-all writer; D > 0: keep-last D per key, waiting for every round of --keys "
                 "samples to be acknowledged before the next")
      ->capture_default_str()
      ->check(CLI::Range(0, 10000));
  CLI11_PARSE(app, argc, argv);
  fzm::app::ShutdownSignal shutdown;
  try {
    fzm::app::apply_logging(common, "fzm-logger-pub");
    fzm::dds::Participant participant(fzm::app::participant_options(common, "fzm-logger-pub"));
    const auto wait = std::chrono::milliseconds(static_cast<std::int64_t>(wait_s * 1000));
    const auto period = rate > 0 ? std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate))
                                 : std::chrono::nanoseconds(0);
    const auto start = std::chrono::steady_clock::now();
    auto run = [&](auto& writer, auto make) -> int {
      if (!writer.wait_for_matched(readers, wait)) {
        spdlog::error("{} reader(s) did not match within {} s", readers, wait_s);
        return 1;
      }
      std::uint64_t written = 0;
      for (std::uint64_t seq = 1; seq <= count && !shutdown.requested(); ++seq) {
        if (period.count() > 0)
          std::this_thread::sleep_until(start + period * static_cast<std::int64_t>(seq - 1));
        if (!writer.write(make(seq), shutdown, wait)) break;
        written = seq;
        if (depth > 0 && (seq % keys == 0 || seq == count) &&
            writer.native().wait_for_acknowledgments(
                eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(wait_s), 0)) !=
                eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
          spdlog::error("sample {} (a round of {}) not acknowledged within {} s", seq, keys, wait_s);
          std::_Exit(1);  // unacknowledged samples: see the note on a stop below
        }
      }
      if (written < count && !shutdown.requested()) {
        spdlog::error("sample {} not written within {} s (refused by the writer)", written + 1, wait_s);
        std::_Exit(1);  // unacknowledged samples: see the note on a stop below
      }
      if (written < count) {
        // Stopped by SIGINT/SIGTERM: say how far it got (fzm-bench-logger
        // --kill-after splits a logger crash's cost with it), and exit 0.
        std::printf("written %llu samples (stopped)\n", static_cast<unsigned long long>(written));
        std::fflush(stdout);
        // No orderly end after a stop: with samples unacknowledged by a
        // reader that died (a killed logger), Fast DDS 2.9 can block for
        // good deleting the keep-all writer (seen in
        // RTPSWriter::release_change, from ~StatefulWriter). A load
        // generator owes no one a clean goodbye.
        std::_Exit(shutdown.requested() ? 0 : 1);
      }
      std::printf("written %llu samples\n", static_cast<unsigned long long>(written));
      const auto s = static_cast<std::int32_t>(wait_s);
      if (writer.native().wait_for_acknowledgments(eprosima::fastrtps::Duration_t(s, 0)) !=
          eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        spdlog::error("not every sample was acknowledged within {} s", wait_s);
        return 1;
      }
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::printf("published %llu samples in %.3f s\n", static_cast<unsigned long long>(count), secs);
      return 0;
    };
    if (topic == "ping") {
      FastWriter<fzm::msg::PingSample> writer(participant, fzm::dds::topics::kPing, history, heartbeat_ms,
                                              depth);
      fzm::msg::PingSample sample;
      sample.payload().resize(payload);
      return run(writer, [&](std::uint64_t seq) -> const fzm::msg::PingSample& {
        sample.seq(seq);
        sample.sent_ns(monotonic_ns());
        for (std::size_t i = 0; i < payload; ++i)
          sample.payload()[i] = static_cast<std::uint8_t>((seq + i) & 0xff);
        return sample;
      });
    }
    FastWriter<fzm::msg::RangeScan> writer(participant, fzm::dds::topics::kRangeScan, history, heartbeat_ms,
                                           depth);
    fzm::msg::RangeScan scan;
    scan.robot_id(id);
    std::vector<std::string> robots;
    for (std::uint32_t k = 1; keys > 1 && k <= keys; ++k) robots.push_back(id + std::to_string(k));
    scan.ranges_m().resize(payload);
    return run(writer, [&](std::uint64_t seq) -> const fzm::msg::RangeScan& {
      if (!robots.empty()) scan.robot_id(robots[(seq - 1) % robots.size()]);
      scan.step(seq);
      scan.stamp_ns(static_cast<std::int64_t>(seq) * 50'000'000);
      for (std::size_t i = 0; i < payload; ++i)
        scan.ranges_m()[i] = static_cast<float>(seq % 97) + 0.5f * static_cast<float>(i);
      return scan;
    });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fzm-logger-pub: %s\n", e.what());
    return 1;
  }
}
