// Who matches whom from discovery data (fzm/dds/endpoint_graph.hpp): the DDS
// request-vs-offered rules by hand, and the report a user reads.
#include "fzm/dds/endpoint_graph.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace fzm::dds {
namespace {

using namespace std::chrono_literals;

Guid guid(std::uint8_t participant, std::uint8_t entity) {
  Guid g{};
  g[0] = participant;
  g[15] = entity;
  return g;
}

GuidPrefix prefix(std::uint8_t participant) {
  GuidPrefix p{};
  p[0] = participant;
  return p;
}

// The project's command topic as the catalogue has it: reliable, volatile,
// a 2 s deadline.
Endpoint command(EndpointKind kind, std::uint8_t participant, std::uint8_t entity) {
  Endpoint e{guid(participant, entity), kind, "fzm/mobile/drive_cmd", "fzm::msg::DriveCommand", {}};
  e.qos.reliable = true;
  e.qos.deadline = 2s;
  return e;
}

TEST(MatchProblems, EqualQosMatches) {
  EXPECT_TRUE(
      match_problems(command(EndpointKind::kWriter, 1, 1), command(EndpointKind::kReader, 2, 1)).empty());
}

TEST(MatchProblems, EachRequestedPolicyStricterThanOfferedIsNamed) {
  auto w = command(EndpointKind::kWriter, 1, 1);
  auto r = command(EndpointKind::kReader, 2, 1);
  w.qos.reliable = false;
  r.qos.durability = 1;
  r.qos.deadline = 100ms;
  r.qos.liveliness = 1;
  r.qos.liveliness_lease = 1s;
  r.qos.exclusive_ownership = true;
  const auto p = match_problems(w, r);
  ASSERT_EQ(p.size(), 6u);
  EXPECT_EQ(p[0], "reliability: requested reliable, offered best effort");
  EXPECT_EQ(p[1], "durability: requested transient local, offered volatile");
  EXPECT_EQ(p[2], "deadline: requested 0.1 s, offered 2 s");
  EXPECT_EQ(p[3], "liveliness: requested manual by participant, offered automatic");
  EXPECT_EQ(p[4], "liveliness lease: requested 1 s, offered infinite");
  EXPECT_EQ(p[5], "ownership: the writer's is shared, the reader's exclusive");
}

TEST(MatchProblems, OfferingMoreThanRequestedMatches) {
  auto w = command(EndpointKind::kWriter, 1, 1);
  auto r = command(EndpointKind::kReader, 2, 1);
  r.qos.reliable = false;       // best effort reader, reliable writer
  w.qos.durability = 1;         // transient local writer, volatile reader
  w.qos.deadline = 50ms;        // a tighter promise than asked
  r.qos.deadline.reset();       // the reader asks for none
  w.qos.liveliness = 2;         // manual by topic offered, automatic asked
  w.qos.liveliness_lease = 1s;  // a lease offered, none asked
  EXPECT_TRUE(match_problems(w, r).empty());
}

TEST(MatchProblems, AReaderWithADeadlineRefusesAWriterWithout) {
  auto w = command(EndpointKind::kWriter, 1, 1);
  w.qos.deadline.reset();
  const auto p = match_problems(w, command(EndpointKind::kReader, 2, 1));
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], "deadline: requested 2 s, offered infinite");
}

TEST(MatchProblems, TypeNamesMustBeEqual) {
  auto r = command(EndpointKind::kReader, 2, 1);
  r.type = "fzm::msg::DriveCmd";
  const auto p = match_problems(command(EndpointKind::kWriter, 1, 1), r);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], "type: the writer's is fzm::msg::DriveCommand, the reader's fzm::msg::DriveCmd");
}

TEST(MatchProblems, AnXcdr2WriterIsNotReadByAnXcdr1Reader) {
  auto w = command(EndpointKind::kWriter, 1, 1);
  w.qos.representations = {Representation::kXcdr2};
  const auto p = match_problems(w, command(EndpointKind::kReader, 2, 1));  // no list: XCDR1 only
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("the writer writes XCDR2, the reader reads XCDR1"), std::string::npos) << p[0];
  // A reader that accepts both reads it; the writer's first is what it uses.
  auto r = command(EndpointKind::kReader, 2, 1);
  r.qos.representations = {Representation::kXcdr1, Representation::kXcdr2};
  EXPECT_TRUE(match_problems(w, r).empty());
  w.qos.representations = {Representation::kXcdr1, Representation::kXcdr2};
  EXPECT_TRUE(match_problems(w, command(EndpointKind::kReader, 2, 1)).empty());
}

TEST(ContractProblem, TopicsOfTheContractMustCarryItsType) {
  EXPECT_FALSE(contract_problem(command(EndpointKind::kWriter, 1, 1)).has_value());
  auto e = command(EndpointKind::kWriter, 1, 1);
  e.type = "fzm_msg::DriveCommand";
  EXPECT_EQ(contract_problem(e).value_or(""),
            "the contract's type for fzm/mobile/drive_cmd is fzm::msg::DriveCommand, this endpoint's "
            "fzm_msg::DriveCommand");
  e = command(EndpointKind::kWriter, 1, 1);
  e.topic = "fzm/mobile/drive_comand";
  EXPECT_EQ(contract_problem(e).value_or(""),
            "fzm/mobile/drive_comand is not a topic of the contract (fzm contracts lists them)");
  e.topic = "mycompany/diagnostics";  // not the project's namespace: not its business
  EXPECT_FALSE(contract_problem(e).has_value());
}

class Graph : public ::testing::Test {
 protected:
  void SetUp() override {
    graph.participant_seen({prefix(1), "fzm-sim", 100});
    graph.participant_seen({prefix(2), "my-navigator", std::nullopt});
    graph.participant_seen({prefix(9), "fzm-status", 900});
    graph.ignore(prefix(9));
  }
  EndpointGraph graph;
};

TEST_F(Graph, LinksEachEndpointToThePeersOnItsTopic) {
  auto reader = command(EndpointKind::kReader, 1, 1);
  reader.qos.deadline = 100ms;  // fzm-sim asks for less than the navigator offers
  graph.endpoint_seen(reader);
  graph.endpoint_seen(command(EndpointKind::kWriter, 2, 1));
  graph.endpoint_seen(command(EndpointKind::kWriter, 9, 1));  // the asker's own: left out
  const auto views = graph.snapshot();
  ASSERT_EQ(views.size(), 2u);  // sorted by name
  EXPECT_EQ(views[0].info.name, "fzm-sim");
  EXPECT_EQ(views[1].info.name, "my-navigator");
  ASSERT_EQ(views[0].endpoints.size(), 1u);
  const auto& e = views[0].endpoints[0];
  ASSERT_EQ(e.peers.size(), 1u);
  EXPECT_EQ(e.peers[0].participant, "my-navigator");
  EXPECT_FALSE(e.peers[0].matches);
  EXPECT_EQ(e.matched(), 0u);
  EXPECT_TRUE(e.broken());
  ASSERT_EQ(e.peers[0].problems.size(), 1u);
  EXPECT_EQ(e.peers[0].problems[0], "deadline: requested 0.1 s, offered 2 s");

  std::ostringstream text;
  print_endpoints(text, views, false, {{100, "sim"}});
  EXPECT_EQ(text.str(),
            "sim = fzm-sim (pid 100): 1 endpoint(s), 1 that cannot connect\n"
            "  reader fzm/mobile/drive_cmd [fzm::msg::DriveCommand]: matches NO writer\n"
            "    not my-navigator's writer: deadline: requested 0.1 s, offered 2 s\n"
            "my-navigator: 1 endpoint(s), 1 that cannot connect\n"
            "  writer fzm/mobile/drive_cmd [fzm::msg::DriveCommand]: matches NO reader\n"
            "    not sim = fzm-sim (pid 100)'s reader: deadline: requested 0.1 s, offered 2 s\n");
}

TEST_F(Graph, AnEndpointWithoutPeersIsNotBrokenAndAGoneParticipantTakesItsEndpoints) {
  graph.endpoint_seen(command(EndpointKind::kReader, 1, 1));
  auto views = graph.snapshot();
  ASSERT_EQ(views[0].endpoints.size(), 1u);
  EXPECT_FALSE(views[0].endpoints[0].broken());
  graph.endpoint_seen(command(EndpointKind::kWriter, 2, 1));
  views = graph.snapshot();
  EXPECT_EQ(views[0].endpoints[0].matched(), 1u);
  std::ostringstream only_broken;
  print_endpoints(only_broken, views, true);
  EXPECT_EQ(only_broken.str(), "");
  graph.participant_gone(prefix(2));
  views = graph.snapshot();
  ASSERT_EQ(views.size(), 1u);
  EXPECT_TRUE(views[0].endpoints[0].peers.empty());
}

TEST_F(Graph, AChangedEndpointIsReplacedAndAGoneOneForgotten) {
  auto w = command(EndpointKind::kWriter, 2, 1);
  graph.endpoint_seen(w);
  w.qos.deadline = 50ms;
  graph.endpoint_seen(w);
  auto views = graph.snapshot();
  ASSERT_EQ(views[1].endpoints.size(), 1u);
  EXPECT_EQ(views[1].endpoints[0].endpoint.qos.deadline, std::chrono::nanoseconds(50ms));
  graph.endpoint_gone(w.guid);
  views = graph.snapshot();
  EXPECT_TRUE(views[1].endpoints.empty());
}

TEST_F(Graph, EndpointsOfAParticipantNotYetKnownAreListedUnderItsPrefix) {
  graph.endpoint_seen(command(EndpointKind::kWriter, 7, 1));
  const auto views = graph.snapshot();
  ASSERT_EQ(views.size(), 3u);
  EXPECT_EQ(views[0].info.name, "07.00.00.00.00.00.00.00.00.00.00.00");
}

}  // namespace
}  // namespace fzm::dds
