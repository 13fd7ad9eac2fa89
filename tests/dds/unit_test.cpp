#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include <unistd.h>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include "fzm/dds/catalogue.hpp"
#include "fzm/dds/domain.hpp"
#include "fzm/dds/domain_lease.hpp"
#include "fzm/dds/participant.hpp"
#include "fzm/dds/shm_ports.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;

// Hand-computed from RTPS 2.2 §9.6.1.1 with Fast DDS's defaults:
// 7400 + 250 d + 10 + 2 p (metatraffic) and 7400 + 250 d + 11 + 2 p (user).
TEST(ShmPorts, WellKnownUnicastPorts) {
  const fzm::dds::PortParameters defaults;
  EXPECT_EQ(fzm::dds::metatraffic_unicast_port(defaults, 0, 0), 7410u);
  EXPECT_EQ(fzm::dds::user_unicast_port(defaults, 0, 0), 7411u);
  EXPECT_EQ(fzm::dds::metatraffic_unicast_port(defaults, 103, 2), 33164u);
  EXPECT_EQ(fzm::dds::user_unicast_port(defaults, 103, 2), 33165u);
  // 11 + 2 * 119 = 249: the last id inside the domain's 250 ports.
  EXPECT_EQ(fzm::dds::max_participant_id(defaults), 119u);
}

struct ShmDir : ::testing::Test {
  std::filesystem::path dir = std::filesystem::temp_directory_path() /
                              ("fzm-shm-ports-" + std::to_string(::getpid()) + "-" +
                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
  ShmDir() { std::filesystem::create_directories(dir); }
  ~ShmDir() override { std::filesystem::remove_all(dir); }
  void touch(const std::string& name) { std::ofstream(dir / name) << ""; }
};

TEST_F(ShmDir, TakesTheLowestIdWithoutAListenerLock) {
  EXPECT_EQ(fzm::dds::unused_shm_participant_id(7, {}, dir), 0u);
  // Domain 7: ids 0 and 1 have ports 9160/9161 and 9162/9163.
  touch("fastrtps_port9160_el");  // id 0's metatraffic listener (live or dead)
  EXPECT_EQ(fzm::dds::unused_shm_participant_id(7, {}, dir), 1u);
  touch("fastrtps_port9163_el");  // id 1's user-data listener only
  EXPECT_EQ(fzm::dds::unused_shm_participant_id(7, {}, dir), 2u);
  // Another domain's ports and another transport's segments do not count.
  EXPECT_EQ(fzm::dds::unused_shm_participant_id(8, {}, dir), 0u);
  EXPECT_EQ(fzm::dds::unused_shm_participant_id(7, {}, dir, "fast_datasharing"), 0u);
}

TEST_F(ShmDir, ASegmentWithoutLockIsReusable) {
  // A listener that closed cleanly removed its lock; its peers may still hold
  // the segment, which a new listener reopens as it is.
  touch("fastrtps_port9160");
  touch("fastrtps_port9161");
  EXPECT_EQ(fzm::dds::unused_shm_participant_id(7, {}, dir), 0u);
}

TEST_F(ShmDir, NoneWhenEveryIdIsTakenOrNoDirectory) {
  const fzm::dds::PortParameters small{.domain_id_gain = 20};  // ids 0..4: 11 + 2 * 4 = 19
  ASSERT_EQ(fzm::dds::max_participant_id(small), 4u);
  for (std::uint32_t id = 0; id <= 4; ++id)
    touch("fastrtps_port" + std::to_string(fzm::dds::metatraffic_unicast_port(small, 0, id)) + "_el");
  EXPECT_EQ(fzm::dds::unused_shm_participant_id(0, small, dir), std::nullopt);
  EXPECT_EQ(fzm::dds::unused_shm_participant_id(0, {}, dir / "absent"), std::nullopt);
}

TEST(Domain, ParsesValidIdsAndRejectsOthers) {
  EXPECT_EQ(fzm::dds::parse_domain_id("0", "x"), 0);
  EXPECT_EQ(fzm::dds::parse_domain_id("232", "x"), 232);
  EXPECT_THROW(fzm::dds::parse_domain_id("233", "x"), std::invalid_argument);
  EXPECT_THROW(fzm::dds::parse_domain_id("-1", "x"), std::invalid_argument);
  EXPECT_THROW(fzm::dds::parse_domain_id("7a", "x"), std::invalid_argument);
  EXPECT_THROW(fzm::dds::parse_domain_id("", "x"), std::invalid_argument);
  try {
    fzm::dds::parse_domain_id("abc", "FZM_DOMAIN");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("FZM_DOMAIN"), std::string::npos);
  }
}

TEST(Domain, ExplicitWinsOverEnvironmentWhichWinsOverZero) {
  ::unsetenv("FZM_DOMAIN");
  EXPECT_EQ(fzm::dds::resolve_domain_id(std::nullopt), 0);
  ::setenv("FZM_DOMAIN", "17", 1);
  EXPECT_EQ(fzm::dds::resolve_domain_id(std::nullopt), 17);
  EXPECT_EQ(fzm::dds::resolve_domain_id(5), 5);
  ::setenv("FZM_DOMAIN", "999", 1);
  EXPECT_THROW(fzm::dds::resolve_domain_id(std::nullopt), std::invalid_argument);
  ::unsetenv("FZM_DOMAIN");
}

TEST(Qos, SpecMapsToFastDdsPolicies) {
  const auto w = fzm::dds::writer_qos(fzm::dds::qos::kHeartbeat);
  EXPECT_EQ(w.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(w.durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(w.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  // A reliable volatile stream's writer keeps a backlog to repair losses;
  // its readers keep the contract's depth.
  EXPECT_EQ(w.history().depth, fzm::dds::kWriterBacklog);
  EXPECT_EQ(fzm::dds::reader_qos(fzm::dds::qos::kHeartbeat).history().depth, 1);
  EXPECT_EQ(w.deadline().period.seconds, 1);
  EXPECT_EQ(w.deadline().period.nanosec, 500'000'000u);
  EXPECT_EQ(w.liveliness().kind, fdds::AUTOMATIC_LIVELINESS_QOS);
  EXPECT_EQ(w.liveliness().lease_duration.seconds, 1);
  EXPECT_EQ(w.data_sharing().kind(), fdds::OFF);

  // Latched and best-effort writers keep the contract's depth.
  EXPECT_EQ(fzm::dds::writer_qos(fzm::dds::qos::kLatched).history().depth, 1);
  EXPECT_EQ(fzm::dds::writer_qos({.reliable = false, .transient_local = false, .depth = 1}).history().depth,
            1);

  const auto r = fzm::dds::reader_qos({.reliable = true, .transient_local = true, .depth = 0});
  EXPECT_EQ(r.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(r.history().kind, fdds::KEEP_ALL_HISTORY_QOS);
  EXPECT_EQ(r.data_sharing().kind(), fdds::OFF);
}

// Resource limits: keep-last endpoints have no limit on keys; keep-all ones
// finite limits, consistent for a keyed type (max_samples = max_instances x
// max_samples_per_instance, which Fast DDS 2.9 checks) and Fast DDS's 5000
// samples for an unkeyed one.
TEST(Qos, ResourceLimitsPerHistoryKindAndKeyness) {
  const auto last = fzm::dds::reader_qos(fzm::dds::qos::kHeartbeat, fzm::dds::Keyed::kYes);
  EXPECT_EQ(last.resource_limits().max_instances, 0);
  EXPECT_EQ(last.resource_limits().max_samples, 0);
  const fzm::dds::QosSpec all{.reliable = true, .depth = 0};
  for (const auto& limits : {fzm::dds::reader_qos(all, fzm::dds::Keyed::kYes).resource_limits(),
                             fzm::dds::writer_qos(all, fzm::dds::Keyed::kYes).resource_limits()}) {
    EXPECT_EQ(limits.max_instances, 256);
    EXPECT_EQ(limits.max_samples_per_instance, 400);
    EXPECT_EQ(limits.max_samples, 256 * 400);
    EXPECT_EQ(limits.allocated_samples, 100) << "a bound, not a preallocation";
  }
  EXPECT_EQ(fzm::dds::reader_qos(all, fzm::dds::Keyed::kNo).resource_limits().max_samples, 5000);
  EXPECT_EQ(fzm::dds::writer_qos(all, fzm::dds::Keyed::kNo).resource_limits().max_samples, 5000);
}

// The catalogue's type names and key-ness must be what fastddsgen generated,
// or readers and writers on the topic would never match.
TEST(Catalogue, MatchesGeneratedTypes) {
  std::set<std::string_view> names;
  fzm::dds::topics::for_each_topic([&](const auto& topic) {
    using PubSub = typename std::decay_t<decltype(topic)>::PubSubType;
    PubSub type;
    SCOPED_TRACE(std::string(topic.spec.name));
    EXPECT_EQ(std::string(type.getName()), topic.spec.type_name);
    EXPECT_EQ(type.m_isGetKeyDefined, topic.spec.keyed);
    EXPECT_TRUE(names.insert(topic.spec.name).second) << "duplicate topic name";
    EXPECT_EQ(topic.spec.name.rfind("fzm/", 0), 0u);
    EXPECT_EQ(std::count(topic.spec.name.begin(), topic.spec.name.end(), '/'), 2);
  });
  EXPECT_GE(names.size(), 18u);
}

TEST(Catalogue, DocsTopicsMdIsTheCatalogue) {
  std::ifstream in(std::string(FZM_SOURCE_DIR) + "/docs/topics.md");
  ASSERT_TRUE(in) << "docs/topics.md missing";
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), fzm::dds::topics_markdown())
      << "docs/topics.md is stale: regenerate it with `fzm contracts --markdown > docs/topics.md`";
}

TEST(Participant, DefaultTransportIsLoopbackAndSharedMemoryOnly) {
  fzm::dds::Participant participant({.domain_id = 231, .name = "unit"});
  fdds::DomainParticipantQos qos = participant.native().get_qos();
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  ASSERT_EQ(qos.transport().user_transports.size(), 2u);
  bool shm = false;
  bool udp = false;
  for (const auto& t : qos.transport().user_transports) {
    if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t)) shm = true;
    if (auto u = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
      udp = true;
      EXPECT_EQ(u->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
    }
  }
  EXPECT_TRUE(shm);
  EXPECT_TRUE(udp);
  EXPECT_EQ(participant.domain_id(), 231);
}

TEST(Participant, MissingProfileFileIsAClearError) {
  try {
    fzm::dds::Participant p({.domain_id = 230, .name = "unit", .profile_file = "/nonexistent/profile.xml"});
    FAIL();
  } catch (const fzm::dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/profile.xml"), std::string::npos);
  }
}

TEST(Participant, WriterAndReaderInOneProcessExchangeASample) {
  fzm::dds::Participant participant({.domain_id = 229, .name = "unit"});
  std::atomic<int> got{0};
  fzm::dds::Reader<fzm::msg::ArmTarget> reader(
      participant, fzm::dds::topics::kArmTarget,
      [&](const fzm::msg::ArmTarget& t, const fzm::dds::SampleMeta& meta) {
        if (t.arm_id().to_string() == "adept" && t.joint_target_rad().size() == 3 &&
            meta.sequence_number == 1)
          got = 1;
      });
  fzm::dds::Writer<fzm::msg::ArmTarget> writer(participant, fzm::dds::topics::kArmTarget);
  ASSERT_TRUE(writer.wait_for_matched(1, std::chrono::seconds(10)));
  fzm::msg::ArmTarget t;
  t.arm_id("adept");
  t.joint_target_rad({0.1, 0.2, 0.3});
  ASSERT_TRUE(writer.write(t));
  for (int i = 0; i < 500 && got.load() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(got.load(), 1);
}

TEST(MatchedPeers, KnowsWhichParticipantsAreMatched) {
  fzm::dds::MatchedPeers peers;
  fzm::dds::Guid a{};
  a.fill(1);
  a[15] = 7;
  fzm::dds::Guid b = a;
  b[11] = 2;  // another participant
  const fzm::dds::GuidPrefix pa{1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};
  fzm::dds::GuidPrefix pb = pa;
  pb[11] = 2;
  EXPECT_FALSE(peers.any_of_participant(pa));
  peers.update(b, +1);
  EXPECT_FALSE(peers.any_of_participant(pa));
  EXPECT_TRUE(peers.any_of_participant(pb));
  peers.update(a, +1);
  EXPECT_TRUE(peers.any_of_participant(pa));
  peers.update(a, -1);
  EXPECT_FALSE(peers.any_of_participant(pa));
  EXPECT_TRUE(peers.any_of_participant(pb));
}

TEST(Participant, AWriterKnowsTheParticipantOfEachMatchedReader) {
  fzm::dds::DomainLease domain;
  fzm::dds::Participant participant({.domain_id = domain.id(), .name = "unit"});
  fzm::dds::Writer<fzm::msg::ArmTarget> writer(participant, fzm::dds::topics::kArmTarget);
  std::mutex mutex;
  std::optional<fzm::dds::GuidPrefix> prefix;  // guarded by mutex
  auto reader = std::make_unique<fzm::dds::Reader<fzm::msg::ArmTarget>>(
      participant, fzm::dds::topics::kArmTarget,
      [&](const fzm::msg::ArmTarget&, const fzm::dds::SampleMeta& meta) {
        std::lock_guard lock(mutex);
        prefix.emplace();
        std::copy_n(meta.writer_guid.begin(), prefix->size(), prefix->begin());
      });
  ASSERT_TRUE(writer.wait_for_matched(1, std::chrono::seconds(10)));
  fzm::msg::ArmTarget t;
  t.arm_id("adept");
  ASSERT_TRUE(writer.write(t));
  auto seen = [&] {
    std::lock_guard lock(mutex);
    return prefix.has_value();
  };
  for (int i = 0; i < 500 && !seen(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(seen());
  // The reader is in this participant: the writer's GUID prefix is its prefix.
  const auto p = [&] {
    std::lock_guard lock(mutex);
    return *prefix;
  }();
  EXPECT_TRUE(writer.events().readers.any_of_participant(p));
  fzm::dds::GuidPrefix other = p;
  other[0] = static_cast<std::uint8_t>(other[0] + 1);
  EXPECT_FALSE(writer.events().readers.any_of_participant(other));
  reader.reset();
  for (int i = 0; i < 500 && writer.matched() > 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(writer.matched(), 0U);
  EXPECT_FALSE(writer.events().readers.any_of_participant(p));
}

}  // namespace

namespace {

// A reader used by polling (no callback) matches like any other and keeps
// what arrives for take().
TEST(Participant, PollingReaderMatchesAndTakes) {
  fzm::dds::Participant participant({.domain_id = 228, .name = "unit"});
  fzm::dds::Reader<fzm::msg::NavigationStatus> reader(participant, fzm::dds::topics::kNavStatus);
  fzm::dds::Writer<fzm::msg::NavigationStatus> writer(participant, fzm::dds::topics::kNavStatus);
  ASSERT_TRUE(writer.wait_for_matched(1, std::chrono::seconds(10)));
  ASSERT_TRUE(reader.wait_for_matched(1, std::chrono::seconds(10)));
  fzm::msg::NavigationStatus s;
  s.robot_id("r1");
  s.goal_id(7);
  ASSERT_TRUE(writer.write(s));
  std::vector<fzm::msg::NavigationStatus> got;
  for (int i = 0; i < 500 && got.empty(); ++i) {
    got = reader.take();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].goal_id(), 7u);
}

}  // namespace
