// DDS between separate processes, through the project's factory: keyed
// samples, late joiners, deadlines, liveliness. Each test has its own domain.
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "fzm/dds/participant.hpp"
#include "fzm/dds/qos.hpp"
#include "fzm/testing/harness.hpp"

namespace {

using namespace std::chrono_literals;
namespace msg = fzm::msg;
namespace topics = fzm::dds::topics;
using fzm::testing::command_for;
using fzm::testing::wait_until;

struct Fixture : ::testing::Test {
  fzm::testing::DomainLease domain;
  fzm::testing::ProcessGroup procs{domain.id()};
  fzm::dds::Participant participant{{.domain_id = domain.id(), .name = "integration-test"}};
};

TEST_F(Fixture, KeyedSamplesCrossProcessesPerInstance) {
  std::mutex m;
  std::map<std::string, std::vector<double>> xs;
  fzm::dds::Reader<msg::MobileState> reader(participant, topics::kMobileState,
                                            [&](const msg::MobileState& s, const fzm::dds::SampleMeta&) {
                                              std::lock_guard lock(m);
                                              xs[s.robot_id().to_string()].push_back(s.pose().x_m());
                                            },
                                            {.depth = 100});
  procs.start("peer", command_for("fzm-test-peer", {"--mode", "keyed", "--count", "5"}));
  ASSERT_TRUE(wait_until(
      [&] {
        std::lock_guard lock(m);
        return xs["r1"].size() == 5 && xs["r2"].size() == 5;
      },
      20s));
  std::lock_guard lock(m);
  EXPECT_EQ(xs.size(), 2u);
  EXPECT_EQ(xs["r1"], (std::vector<double>{1, 2, 3, 4, 5}));
  EXPECT_EQ(xs["r2"], (std::vector<double>{-1, -2, -3, -4, -5}));
}

// One state each of robots r1..rN.
void write_states_of_robots(fzm::dds::Writer<msg::MobileState>& writer, int robots) {
  for (int k = 1; k <= robots; ++k) {
    msg::MobileState s;
    s.robot_id("r" + std::to_string(k));
    s.step(1);
    EXPECT_TRUE(writer.write(s)) << "robot r" << k;
  }
}

// Sixty-four robots' states from another participant, written with this
// history (nullopt: the topic's keep-last; 0: keep-all): every key arrives.
void sixty_four_robots_arrive(Fixture& f, std::optional<int> depth) {
  std::mutex m;
  std::set<std::string> seen;
  fzm::dds::Reader<msg::MobileState> reader(f.participant, topics::kMobileState,
                                            [&](const msg::MobileState& s, const fzm::dds::SampleMeta&) {
                                              std::lock_guard lock(m);
                                              seen.insert(s.robot_id().to_string());
                                            },
                                            {.depth = depth});
  fzm::dds::Participant sender({.domain_id = f.domain.id(), .name = "integration-test-fleet"});
  fzm::dds::Writer<msg::MobileState> writer(sender, topics::kMobileState, {.depth = depth});
  ASSERT_TRUE(wait_until([&] { return writer.matched() == 1; }, 20s));
  write_states_of_robots(writer, 64);
  ASSERT_TRUE(wait_until(
      [&] {
        std::lock_guard lock(m);
        return seen.size() == 64;
      },
      20s));
}

// A fleet's worth of keys: Fast DDS's default allows 10 instances per
// writer and reader, and an 11th robot's samples were refused
// (fzm-bench-fleet at 16 robots); the factory lifts the limit.
TEST_F(Fixture, SixtyFourRobotsKeysAllArrive) {
  sixty_four_robots_arrive(*this, std::nullopt);
}

// The same with keep-all endpoints on both sides (the logger's readers, the
// benches' publishers): Fast DDS's default of 10 instances refused the
// 11th robot here too (the writer's write failed).
TEST_F(Fixture, SixtyFourRobotsKeysAllArriveKeepAll) {
  sixty_four_robots_arrive(*this, 0);
}

// More robots than a keep-all reader's key limit (the logger's readers):
// Fast DDS 2.9 acknowledges the extra keys' samples and drops them; the
// reader counts them as dropped for the limit, so the logger can count them
// as lost instead of losing them silently.
TEST_F(Fixture, SamplesOfKeysBeyondAKeepAllReadersLimitAreCountedAsDropped) {
  constexpr int kRobots = fzm::dds::kKeepAllMaxInstances + 8;
  std::mutex m;
  std::set<std::string> seen;
  std::atomic<std::uint64_t> hooked{0};
  fzm::dds::EndpointOptions options{.depth = 0};
  options.hooks.on_instance_limit_drop = [&](std::uint64_t total) { hooked.store(total); };
  fzm::dds::Reader<msg::MobileState> reader(
      participant, topics::kMobileState,
      [&](const msg::MobileState& s, const fzm::dds::SampleMeta&) {
        std::lock_guard lock(m);
        seen.insert(s.robot_id().to_string());
      },
      options);
  fzm::dds::Participant sender({.domain_id = domain.id(), .name = "integration-test-fleet"});
  fzm::dds::Writer<msg::MobileState> writer(sender, topics::kMobileState);  // keep-last: no key limit
  ASSERT_TRUE(wait_until([&] { return writer.matched() == 1; }, 20s));
  write_states_of_robots(writer, kRobots);
  ASSERT_TRUE(wait_until(
      [&] {
        std::lock_guard lock(m);
        return seen.size() + reader.events().instance_limit_drops.load() == static_cast<std::size_t>(kRobots);
      },
      20s))
      << "delivered " << seen.size() << ", dropped " << reader.events().instance_limit_drops.load();
  std::lock_guard lock(m);
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(fzm::dds::kKeepAllMaxInstances));
  EXPECT_EQ(reader.events().instance_limit_drops.load(), 8u);
  EXPECT_EQ(hooked.load(), 8u);
}

TEST_F(Fixture, TransientLocalSampleReachesLateJoiner) {
  auto& peer = procs.start("peer", command_for("fzm-test-peer", {"--mode", "latched"}), {},
                           fzm::process::Output::kPipe);
  ASSERT_TRUE(fzm::testing::wait_for_line(peer, "published", 20s));
  // The reader is created only after the sample was written.
  std::mutex m;
  std::vector<msg::LocalGoal> goals;
  fzm::dds::Reader<msg::LocalGoal> reader(participant, topics::kLocalGoal,
                                          [&](const msg::LocalGoal& g, const fzm::dds::SampleMeta&) {
                                            std::lock_guard lock(m);
                                            goals.push_back(g);
                                          });
  ASSERT_TRUE(wait_until(
      [&] {
        std::lock_guard lock(m);
        return !goals.empty();
      },
      20s));
  std::lock_guard lock(m);
  ASSERT_EQ(goals.size(), 1u);
  EXPECT_EQ(goals[0].robot_id().to_string(), "r9");
  EXPECT_EQ(goals[0].goal_id(), 42u);
  EXPECT_DOUBLE_EQ(goals[0].position().x_m(), 3.5);
  EXPECT_DOUBLE_EQ(goals[0].position().y_m(), -2.25);
}

TEST_F(Fixture, DeadlineMissedFiresWhenPublisherGoesSilent) {
  std::atomic<int> received{0};
  fzm::dds::Reader<msg::MobileState> reader(
      participant, topics::kMobileState,
      [&](const msg::MobileState&, const fzm::dds::SampleMeta&) { received.fetch_add(1); });
  auto& peer =
      procs.start("peer", command_for("fzm-test-peer", {"--mode", "silent-after", "--duration-ms", "600"}),
                  {}, fzm::process::Output::kPipe);
  ASSERT_TRUE(fzm::testing::wait_for_line(peer, "silent", 20s));
  ASSERT_GT(received.load(), 0);
  const auto missed_before = reader.events().deadline_missed.load();
  // The stream's deadline is 2 s: it must be reported within a few seconds
  // of the last sample, while the peer is still alive (matched).
  EXPECT_TRUE(wait_until([&] { return reader.events().deadline_missed.load() > missed_before; }, 8s));
  EXPECT_EQ(reader.matched(), 1u);
}

TEST_F(Fixture, KilledProcessLivelinessLossIsSeen) {
  fzm::dds::Reader<msg::Heartbeat> reader(participant, topics::kHeartbeat,
                                          [](const msg::Heartbeat&, const fzm::dds::SampleMeta&) {});
  auto& peer =
      procs.start("peer", command_for("fzm-test-peer", {"--mode", "idle"}), {}, fzm::process::Output::kPipe);
  ASSERT_TRUE(fzm::testing::wait_for_line(peer, "alive", 20s));
  ASSERT_TRUE(wait_until([&] { return reader.events().alive_writers.load() == 1; }, 20s));
  EXPECT_EQ(reader.events().liveliness_lost.load(), 0u);
  ::kill(peer.pid(), SIGKILL);
  // Heartbeat lease is 1 s.
  EXPECT_TRUE(wait_until([&] { return reader.events().liveliness_lost.load() >= 1; }, 6s));
  EXPECT_EQ(reader.events().alive_writers.load(), 0);
}

// A process killed (SIGKILL) and started again must hear its peers again. On
// Fast DDS 2.9 it did not when the new participant reused the dead one's
// shared-memory port (fzm/dds/shm_ports.hpp): the peers kept writing into the
// removed segment. The listener is kept busy in its receive thread (a flood,
// 2 ms per sample), where a kill finds it not waiting and the peers' health
// check cannot notice it died. Three kills, three restarts.
TEST_F(Fixture, ProcessRestartedAfterSigkillHearsItsPeers) {
  fzm::dds::Writer<msg::MobileState> writer(participant, topics::kMobileState);
  std::atomic<bool> stop{false};
  std::thread flood([&] {
    for (std::uint64_t step = 0; !stop.load(); ++step) {
      msg::MobileState s;
      s.robot_id("r1");
      s.step(step);
      writer.write(s);
      std::this_thread::sleep_for(500us);
    }
  });
  for (int round = 0; round < 3; ++round) {
    auto& listener = procs.start("listener-" + std::to_string(round),
                                 command_for("fzm-test-peer", {"--mode", "listen", "--work-ms", "2"}), {},
                                 fzm::process::Output::kPipe);
    EXPECT_TRUE(fzm::testing::wait_for_line(listener, "heard", 15s))
        << "start " << round + 1 << " of the listener heard nothing in 15 s";
    ::kill(listener.pid(), SIGKILL);
    EXPECT_TRUE(listener.wait_for(5s).has_value());
  }
  stop = true;
  flood.join();
}

// Deleting a writer whose reader has died (SIGKILL: still matched until its
// participant's lease runs out) ends. Fast DDS 2.9 hands a deleted writer's
// samples back to its pool one by one while the writer's periodic heartbeat
// (every 2 ms while a reader has not acknowledged, qos.cpp) still runs; a
// heartbeat between two hand-backs read a recycled sample's sequence number
// and counted gaps up to it for ever, holding the lock the deleting thread
// waits on (a hang in CI, of the test above, at its end). A hundred writers
// with 500 samples each (a long hand-back) written beside a dead reader and
// deleted; a deletion that has not ended in 20 s ends the test with a
// message.
TEST_F(Fixture, WriterBesideADeadReaderIsDeletedInTime) {
  auto& listener = procs.start("listener", command_for("fzm-test-peer", {"--mode", "listen"}), {},
                               fzm::process::Output::kPipe);
  {
    fzm::dds::Writer<msg::MobileState> first(participant, topics::kMobileState);
    ASSERT_TRUE(first.wait_for_matched(1, 20s));
    std::atomic<bool> heard{false};
    std::thread waiter([&] { heard = fzm::testing::wait_for_line(listener, "heard", 15s); });
    for (std::uint64_t step = 0; step < 15'000 && !heard.load(); ++step) {
      msg::MobileState s;
      s.robot_id("r1");
      s.step(step);
      first.write(s);
      std::this_thread::sleep_for(1ms);
    }
    waiter.join();
    ASSERT_TRUE(heard.load()) << "the listener heard nothing in 15 s";
  }
  ::kill(listener.pid(), SIGKILL);
  ASSERT_TRUE(listener.wait_for(5s).has_value());

  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  int deleting = -1;
  std::thread watchdog([&] {
    std::unique_lock lock(m);
    int seen = -2;
    while (!done) {
      if (!cv.wait_for(lock, 20s, [&] { return done || deleting != seen; })) {
        std::fprintf(stderr, "deleting writer %d beside a dead reader has not ended in 20 s\n", deleting);
        std::_Exit(1);
      }
      seen = deleting;
    }
  });
  // Writers deleted beside the dead reader. The dead participant's reader
  // is matched at once while its lease (20 s from the kill) lasts; on a slow
  // machine (a sanitizer build beside other tests: 66 of the hundred in
  // 20 s, measured) the lease runs out first, and the loop ends at the first
  // writer that matches nothing rather than wait 5 s for each of the rest.
  int beside_dead = 0;
  for (int k = 0; k < 100; ++k) {
    auto writer = std::make_unique<fzm::dds::Writer<msg::MobileState>>(
        participant, topics::kMobileState, fzm::dds::EndpointOptions{.depth = 500});
    if (!writer->wait_for_matched(1, 5s)) break;
    for (std::uint64_t step = 0; step < 500; ++step) {
      msg::MobileState s;
      s.robot_id("r1");
      s.step(step);
      writer->write(s);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500 + 37 * (k % 50)));
    {
      std::lock_guard lock(m);
      deleting = k;
    }
    cv.notify_all();
    writer.reset();
    ++beside_dead;
  }
  {
    std::lock_guard lock(m);
    done = true;
  }
  cv.notify_all();
  watchdog.join();
  EXPECT_GE(beside_dead, 10) << "only " << beside_dead << " writers were deleted beside the dead reader";
}

TEST_F(Fixture, ServiceStopsCleanlyOnSigterm) {
  auto& peer =
      procs.start("peer", command_for("fzm-test-peer", {"--mode", "idle"}), {}, fzm::process::Output::kPipe);
  ASSERT_TRUE(fzm::testing::wait_for_line(peer, "alive", 20s));
  peer.signal_group(SIGTERM);
  const auto status = peer.wait_for(10s);
  ASSERT_TRUE(status.has_value());
  EXPECT_TRUE(status->success()) << status->describe();
}

}  // namespace
