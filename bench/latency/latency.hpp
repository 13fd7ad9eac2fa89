#pragma once
// Round-trip latency between two processes over the project's DDS factory:
// the ping side writes a PingSample on fzm/bench/ping, the pong side echoes
// it on fzm/bench/pong, the ping side waits for the echo before the next.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fzm/dds/participant.hpp"

namespace fzm::bench {

struct LatencyStats {
  std::size_t samples = 0;
  std::size_t timeouts = 0;
  double median_us = 0;
  double p90_us = 0;
  double p99_us = 0;
  double max_us = 0;
};

// Percentiles of round-trip times (microseconds), nearest-rank.
LatencyStats summarize(std::vector<double> rtt_us, std::size_t timeouts);

// The QoS of the ping-pong. kBench: the catalogue's fzm/bench/ping and
// fzm/bench/pong as they are (reliable, keep-last 1, no deadline). kLoop:
// the same topics with the navigator loop's QoS endpoint by endpoint, so a
// loop can be set beside a round trip that pays what its topics pay: the
// ping written as fzm-sim writes state and scan and the pong as
// fzm-navigator writes its command (offering the catalogue's stream and
// command deadlines), the ping read as fzm-navigator reads its inputs (no
// deadline requested) and the pong read as fzm-sim reads commands (the
// command deadline requested). Fast DDS re-arms a deadline timer, waking
// its event thread, on every sample an endpoint with a deadline writes or
// reads. Both sides of one ping-pong must use the same.
enum class RawQos { kBench, kLoop };
RawQos parse_raw_qos(const std::string& name);  // "bench" or "loop"; throws std::invalid_argument

// Echoes every ping until `stop` returns true.
void run_pong(dds::Participant& participant, const std::function<bool()>& stop, RawQos qos = RawQos::kBench);

// The ping side, one round trip at a time, so that another measurement can
// be interleaved with it round trip by round trip (both then see the same
// machine load). The echo is timed on the middleware thread that receives it.
class Pinger {
 public:
  // Waits up to 20 s for the pong side (throws std::runtime_error).
  Pinger(dds::Participant& participant, std::size_t payload_bytes, RawQos qos = RawQos::kBench);
  ~Pinger();
  Pinger(const Pinger&) = delete;
  Pinger& operator=(const Pinger&) = delete;
  // Microseconds, or a negative value when no echo came within `timeout`.
  double round_trip_us(std::chrono::milliseconds timeout = std::chrono::milliseconds(1000));

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// `warmup` round trips, then `count` measured ones, `payload_bytes` each.
LatencyStats run_ping(dds::Participant& participant, std::size_t payload_bytes, std::size_t warmup,
                      std::size_t count, RawQos qos = RawQos::kBench,
                      std::chrono::milliseconds timeout = std::chrono::milliseconds(1000));

std::string format_row(const std::string& label, const LatencyStats& s);

}  // namespace fzm::bench
