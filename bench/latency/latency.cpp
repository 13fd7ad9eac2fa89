#include "latency.hpp"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <stdexcept>

namespace fzm::bench {
namespace {

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

double rank(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0;
  const auto idx = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size()))) - 1;
  return sorted[std::min(idx, sorted.size() - 1)];
}

// kLoop's endpoints (latency.hpp): the ping as state and scan, the pong
// as the command.
dds::EndpointOptions ping_writer(RawQos qos) {
  dds::EndpointOptions o;
  if (qos == RawQos::kLoop) o.deadline = dds::topics::kMobileState.spec.qos.deadline;
  return o;
}
dds::EndpointOptions ping_reader(RawQos) {
  return {};  // kLoop: as fzm-navigator's input readers, no deadline
}
dds::EndpointOptions pong_endpoint(RawQos qos) {
  dds::EndpointOptions o;
  if (qos == RawQos::kLoop) o.deadline = dds::topics::kDriveCommand.spec.qos.deadline;
  return o;
}

}  // namespace

RawQos parse_raw_qos(const std::string& name) {
  if (name == "bench") return RawQos::kBench;
  if (name == "loop") return RawQos::kLoop;
  throw std::invalid_argument("latency: unknown QoS '" + name + "' (bench or loop)");
}

LatencyStats summarize(std::vector<double> rtt_us, std::size_t timeouts) {
  std::sort(rtt_us.begin(), rtt_us.end());
  LatencyStats s;
  s.samples = rtt_us.size();
  s.timeouts = timeouts;
  s.median_us = rank(rtt_us, 0.5);
  s.p90_us = rank(rtt_us, 0.9);
  s.p99_us = rank(rtt_us, 0.99);
  s.max_us = rtt_us.empty() ? 0 : rtt_us.back();
  return s;
}

void run_pong(dds::Participant& participant, const std::function<bool()>& stop, RawQos qos) {
  dds::Writer<msg::PingSample> pong(participant, dds::topics::kPong, pong_endpoint(qos));
  // Echo from the listener thread: no extra hand-off on the measured path.
  dds::Reader<msg::PingSample> ping(
      participant, dds::topics::kPing,
      [&pong](const msg::PingSample& s, const dds::SampleMeta&) { pong.write(s); }, ping_reader(qos));
  while (!stop()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
}

struct Pinger::State {
  std::mutex m;
  std::condition_variable cv;
  std::uint64_t echoed = 0;
  std::int64_t echoed_at = 0;
  std::uint64_t seq = 0;
  msg::PingSample sample;
  dds::Writer<msg::PingSample> ping;
  dds::Reader<msg::PingSample> pong;

  State(dds::Participant& participant, RawQos qos)
      : ping(participant, dds::topics::kPing, ping_writer(qos)),
        pong(
            participant, dds::topics::kPong,
            [this](const msg::PingSample& s, const dds::SampleMeta&) {
              const auto t = now_ns();
              {
                std::lock_guard lock(m);
                echoed = s.seq();
                echoed_at = t;
              }
              cv.notify_one();
            },
            pong_endpoint(qos)) {}
};

Pinger::Pinger(dds::Participant& participant, std::size_t payload_bytes, RawQos qos)
    : state_(std::make_unique<State>(participant, qos)) {
  if (!state_->ping.wait_for_matched(1, std::chrono::seconds(20)) ||
      !state_->pong.wait_for_matched(1, std::chrono::seconds(20))) {
    throw std::runtime_error("latency: the pong side was not discovered within 20 s");
  }
  state_->sample.payload(std::vector<std::uint8_t>(payload_bytes, 0xA5));
}

Pinger::~Pinger() = default;

double Pinger::round_trip_us(std::chrono::milliseconds timeout) {
  auto& st = *state_;
  const auto i = ++st.seq;
  st.sample.seq(i);
  const auto t0 = now_ns();
  st.sample.sent_ns(t0);
  st.ping.write(st.sample);
  std::unique_lock lock(st.m);
  if (!st.cv.wait_for(lock, timeout, [&] { return st.echoed == i; })) return -1.0;
  return static_cast<double>(st.echoed_at - t0) / 1000.0;
}

LatencyStats run_ping(dds::Participant& participant, std::size_t payload_bytes, std::size_t warmup,
                      std::size_t count, RawQos qos, std::chrono::milliseconds timeout) {
  Pinger pinger(participant, payload_bytes, qos);
  std::vector<double> rtt;
  rtt.reserve(count);
  std::size_t timeouts = 0;
  for (std::size_t i = 1; i <= warmup + count; ++i) {
    const double us = pinger.round_trip_us(timeout);
    if (us < 0) {
      ++timeouts;
    } else if (i > warmup) {
      rtt.push_back(us);
    }
  }
  return summarize(std::move(rtt), timeouts);
}

std::string format_row(const std::string& label, const LatencyStats& s) {
  char line[256];
  std::snprintf(line, sizeof line, "| %-22s | %7zu | %9.1f | %9.1f | %9.1f | %9.1f | %5zu |", label.c_str(),
                s.samples, s.median_us, s.p90_us, s.p99_us, s.max_us, s.timeouts);
  return line;
}

}  // namespace fzm::bench
