// fzm-navigator as a process, over DDS, against its contract
// (docs/navigator.md, "Contract"): each clause of the conformance kit
// (common/conform, the same clauses `fzm conform navigator` runs) is one
// test. Runs against a replacement too: FZM_NAVIGATOR_BIN="my-navigator --flag".
// The test after them is the project's own.
#include <gmock/gmock.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>

#include "fzm/conform/fake_sim.hpp"
#include "fzm/dds/endpoint_graph.hpp"
#include "fzm/testing/conform.hpp"
#include "fzm/testing/harness.hpp"

namespace fzm::navigator {
namespace {

class NavigatorContract : public fzm::testing::ClauseTest {};

TEST_P(NavigatorContract, Holds) {
  expect_clause_holds("navigator", "fzm-navigator");
}

INSTANTIATE_TEST_SUITE_P(Clauses, NavigatorContract,
                         ::testing::ValuesIn(fzm::testing::clause_ids("navigator")),
                         fzm::testing::clause_test_name);

// Lockstep: a step whose manifest lists a local goal that never comes is not
// answered, and the navigator says which input it waits for and how many
// writers its reader of that topic matches (docs/deploy.md, "A pair that
// never matches": 0 there).
TEST(NavigatorLockstep, NamesTheInputAStepStillWaitsFor) {
  using namespace std::chrono_literals;
  fzm::testing::DomainLease domain;
  fzm::testing::ProcessGroup procs{domain.id()};
  conform::FakeSim sim{domain.id(), conform::FakeSim::Protocol::kLockstep};
  auto& navigator =
      procs.start("navigator", fzm::testing::command_for("fzm-navigator", {}), {}, process::Output::kPipe);
  ASSERT_TRUE(sim.wait_matched(30s)) << "the navigator did not match the contract's topics";
  sim.list_output({"planner", std::string(dds::topics::kLocalGoal.spec.name), "r1", 1});
  EXPECT_FALSE(sim.lockstep_step(0, {{"r1", {}, {}}}, 4s))
      << "step 0 was answered without the goal its manifest lists";
  std::vector<std::string> log;
  ASSERT_TRUE(fzm::testing::wait_for_log(navigator, "still waiting", 5s, &log))
      << "no word of the missing input in the navigator's log";
  EXPECT_THAT(log.back(), ::testing::HasSubstr("navigator: r1: step 0: still waiting after 2.0 s for "
                                               "fzm/nav/local_goal from planner (key 'r1', seq 1; this "
                                               "reader matches 1 writer(s))"));
}

// A profile file that keeps to this host as the built-in transport does
// (shared memory, UDPv4 on 127.0.0.1 only): what `--inputs auto` must not
// trust, since a profile may as well reach other hosts.
std::filesystem::path write_loopback_profile() {
  const auto path = std::filesystem::temp_directory_path() /
                    ("fzm-navigator-inputs-" + std::to_string(::getpid()) + ".xml");
  std::ofstream(path) << R"(<?xml version="1.0" encoding="UTF-8" ?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor><transport_id>shm</transport_id><type>SHM</type></transport_descriptor>
    <transport_descriptor>
      <transport_id>udp</transport_id><type>UDPv4</type>
      <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="loopback" is_default_profile="true">
    <rtps>
      <userTransports><transport_id>shm</transport_id><transport_id>udp</transport_id></userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
)";
  return path;
}

// How the navigator reads its state and scan, from what its readers
// announce in discovery: reliable or not (nullopt until both are seen, or
// when the two differ).
std::optional<bool> announced_inputs_reliable(const dds::EndpointGraph& graph) {
  std::optional<bool> state, scan;
  for (const auto& p : graph.snapshot()) {
    if (p.info.name != "fzm-navigator") continue;
    for (const auto& e : p.endpoints) {
      if (e.endpoint.kind != dds::EndpointKind::kReader) continue;
      if (e.endpoint.topic == dds::topics::kMobileState.spec.name) state = e.endpoint.qos.reliable;
      if (e.endpoint.topic == dds::topics::kRangeScan.spec.name) scan = e.endpoint.qos.reliable;
    }
  }
  if (!state || !scan || *state != *scan) return std::nullopt;
  return state;
}

// `--inputs auto` (the default) reads state and scan best-effort on the
// built-in loopback transport — the simulator on this host, over shared
// memory — and reliably when a profile file decides the transport; an
// explicit choice wins either way.
TEST(NavigatorInputs, AutoIsBestEffortOnTheLoopbackTransportAndReliableUnderAProfile) {
  using namespace std::chrono_literals;
  const auto profile = write_loopback_profile();
  struct Case {
    std::vector<std::string> args;
    bool reliable;
  };
  const std::vector<Case> cases{{{}, false},
                                {{"--inputs", "reliable"}, true},
                                {{"--profile", profile.string()}, true},
                                {{"--profile", profile.string(), "--inputs", "best-effort"}, false}};
  for (const Case& c : cases) {
    std::string what = "fzm-navigator";
    for (const auto& a : c.args) what += " " + a;
    fzm::testing::DomainLease domain;
    dds::EndpointGraph graph;
    dds::Participant participant({.domain_id = domain.id(), .name = "inputs-test", .discovery = &graph});
    fzm::testing::ProcessGroup procs{domain.id()};
    procs.start("navigator", fzm::testing::command_for("fzm-navigator", c.args));
    std::optional<bool> reliable;
    EXPECT_TRUE(fzm::testing::wait_until(
        [&] {
          reliable = announced_inputs_reliable(graph);
          return reliable.has_value();
        },
        20s))
        << what << ": its state and scan readers were not seen";
    if (reliable) {
      EXPECT_EQ(*reliable, c.reliable) << what;
    }
  }
  std::filesystem::remove(profile);
}

}  // namespace
}  // namespace fzm::navigator
