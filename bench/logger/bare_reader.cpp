// fzm-bench-logger-bare-reader: the floor fzm-bench-logger measures the
// logger against. A Fast DDS reader of the same topic with the same QoS and
// the same type support as fzm-logger's (RawPubSubType: the payload copied
// out as bytes, nothing decoded), woken the same way (the listener only
// notifies; a drain thread takes loaned batches of up to 4,096), which then
// does nothing with its samples but count them. What the logger adds above
// this — building its Sample records, the store's queue, SQLite — is what
// the ratio logger / bare shows.
//
// Prints one line when --count samples have arrived (or on SIGTERM/SIGINT):
//   received N first_ns F last_ns L lost K
// with the reception timestamps of the first and last sample.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <limits>
#include <mutex>
#include <thread>

#include <CLI/CLI.hpp>

#include "fzm/app/service.hpp"
#include "fzm/logger/endpoints.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using namespace fzm::logger;

struct Counts {
  std::uint64_t received = 0;
  std::int64_t first_ns = std::numeric_limits<std::int64_t>::max();
  std::int64_t last_ns = 0;
};

// Takes everything waiting, in loaned batches, and only counts it.
void take_all(fdds::DataReader& reader, Counts& counts) {
  fdds::LoanableSequence<RawSample> data;
  fdds::SampleInfoSeq infos;
  while (reader.take(data, infos, RawReader::kDrainTake) == ReturnCode_t::RETCODE_OK) {
    for (fdds::LoanableCollection::size_type i = 0; i < infos.length(); ++i) {
      if (!infos[i].valid_data) continue;
      const auto t = infos[i].reception_timestamp.to_ns();
      counts.first_ns = std::min(counts.first_ns, t);
      counts.last_ns = std::max(counts.last_ns, t);
      ++counts.received;
    }
    reader.return_loan(data, infos);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"A reader that only counts what it receives: the floor of fzm-bench-logger",
               "fzm-bench-logger-bare-reader"};
  fzm::app::CommonOptions common;
  fzm::app::add_common_options(app, common);
  std::string topic_name = "fzm/bench/ping";
  std::uint64_t count = 0;
  double timeout_s = 600;
  int ack_delay_ms = static_cast<int>(RawReader::kDrainAckDelay.count());
  app.add_option("--topic", topic_name, "catalogue topic to read")->capture_default_str();
  app.add_option("--count", count, "exit once this many samples have arrived (0: run until stopped)")
      ->capture_default_str();
  app.add_option("--timeout", timeout_s, "give up after this many seconds")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--ack-delay-ms", ack_delay_ms, "as fzm-logger's --ack-delay-ms")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  CLI11_PARSE(app, argc, argv);
  fzm::app::ShutdownSignal shutdown;
  try {
    fzm::app::apply_logging(common, "fzm-bench-logger-bare-reader");
    const auto* topic = find_catalogue_topic(topic_name);
    if (topic == nullptr) {
      std::fprintf(stderr, "fzm-bench-logger-bare-reader: %s is not a topic of the catalogue\n",
                   topic_name.c_str());
      return 2;
    }
    fzm::dds::Participant participant(fzm::app::participant_options(common, "fzm-bench-logger-bare-reader"));
    std::mutex mutex;
    std::condition_variable wake;
    std::atomic<bool> pending{false};
    std::atomic<std::uint64_t> lost{0};
    fzm::dds::EndpointOptions endpoint;
    endpoint.heartbeat_response_delay = std::chrono::milliseconds(ack_delay_ms);
    endpoint.hooks.on_sample_lost = [&](std::uint64_t total) { lost.store(total); };
    // The logger's own notify: only the first arrival after a drain began
    // takes the lock.
    RawReader reader(participant, topic->info, recording_qos(topic->info), RawReader::Drain{[&] {
                       if (pending.exchange(true, std::memory_order_acq_rel)) return;
                       std::lock_guard lock(mutex);
                       wake.notify_one();
                     }},
                     std::move(endpoint));
    Counts counts;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (!shutdown.requested() && (count == 0 || counts.received < count) &&
           std::chrono::steady_clock::now() < give_up) {
      {
        std::unique_lock lock(mutex);
        // The timeout bounds a missed wake-up and lets a signal be seen.
        wake.wait_for(lock, std::chrono::milliseconds(50), [&] { return pending.load(); });
      }
      pending.store(false, std::memory_order_release);
      take_all(reader.native(), counts);
    }
    std::printf("received %llu first_ns %lld last_ns %lld lost %llu\n",
                static_cast<unsigned long long>(counts.received),
                static_cast<long long>(counts.received > 0 ? counts.first_ns : 0),
                static_cast<long long>(counts.last_ns), static_cast<unsigned long long>(lost.load()));
    std::fflush(stdout);
    return count == 0 || counts.received >= count ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fzm-bench-logger-bare-reader: %s\n", e.what());
    return 1;
  }
}
