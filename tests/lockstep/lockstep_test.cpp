#include "fzm/lockstep/lockstep.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

namespace {

using fzm::lockstep::HeldInputs;
using fzm::lockstep::Manifest;
using fzm::lockstep::Mark;
using fzm::lockstep::Origin;
using fzm::lockstep::OutputLedger;

int rank(std::string_view topic) {
  if (topic == "world") return 0;
  if (topic == "state") return 1;
  if (topic == "goal") return 2;
  return 9;
}

TEST(OutputLedger, CountsPerTopicAndKeyAndReportsTheNewest) {
  OutputLedger ledger("planner");
  EXPECT_EQ(ledger.stamp("goal", "r1", 0).seq, 1u);
  EXPECT_EQ(ledger.stamp("goal", "r1", 3).seq, 2u);
  EXPECT_EQ(ledger.stamp("goal", "r2", 3).seq, 1u);
  const Origin o = ledger.stamp("plan", "r1", 7);
  EXPECT_EQ(o.writer, "planner");
  EXPECT_EQ(o.step, 7u);
  EXPECT_EQ(o.seq, 1u);
  EXPECT_EQ(ledger.marks(),
            (std::vector<Mark>{
                {"planner", "goal", "r1", 2}, {"planner", "goal", "r2", 1}, {"planner", "plan", "r1", 1}}));
}

TEST(Manifest, MergeKeepsTheNewestAndGatesOnlyParticipantsAndTheSimulator) {
  Manifest m({"planner"}, {{"planner", "goal", "r1", 4}});
  m.merge({{"planner", "goal", "r1", 2}, {"sim", "state", "r1", 9}});
  EXPECT_EQ(m.seq("planner", "goal", "r1"), 4u);
  EXPECT_EQ(m.seq("sim", "state", "r1"), 9u);
  EXPECT_FALSE(m.seq("sim", "state", "r2"));
  EXPECT_TRUE(m.gated("planner"));
  EXPECT_TRUE(m.gated("sim"));
  EXPECT_FALSE(m.gated("navigator"));
  EXPECT_FALSE(m.gated(""));
  EXPECT_FALSE(Manifest().active());
  EXPECT_FALSE(Manifest().gated("sim"));  // an older driver's clock: nothing waits
  EXPECT_TRUE(Manifest::before_first_clock().gated("planner"));
  EXPECT_FALSE(Manifest::before_first_clock().gated(""));
}

TEST(HeldInputs, BeforeTheFirstClockOnlyUnstampedSamplesCount) {
  HeldInputs<std::string> in(rank);
  in.push("request", "goal", "r1", {"sim", 0, 1});
  in.push("user", "goal", "r1", {"", 0, 0});
  EXPECT_EQ(in.release(Manifest::before_first_clock()), (std::vector<std::string>{"user"}));
  EXPECT_EQ(in.release(Manifest({}, {{"sim", "goal", "r1", 1}})), (std::vector<std::string>{"request"}));
}

TEST(HeldInputs, MissingNamesWhatTheManifestPromisesAndHasNotArrived) {
  HeldInputs<std::string> in(rank);
  const Manifest m({"planner"},
                   {{"planner", "goal", "r1", 2}, {"sim", "state", "r1", 5}, {"sim", "state", "r2", 5}});
  in.push("goal1", "goal", "r1", {"planner", 0, 1});
  auto missing = in.missing(m, {});
  ASSERT_EQ(missing.size(), 3u);
  EXPECT_EQ(missing[0], (Mark{"planner", "goal", "r1", 2}));
  // An interest that reads r1 only does not wait for r2.
  const auto r1_only = [](std::string_view, std::string_view key) { return key == "r1"; };
  EXPECT_EQ(in.missing(m, r1_only).size(), 2u);
  in.push("goal2", "goal", "r1", {"planner", 1, 2});
  in.push("state5", "state", "r1", {"sim", 5, 5});
  EXPECT_TRUE(in.missing(m, r1_only).empty());
}

TEST(DescribeMissing, NamesEachMarkAndTheWritersItsReaderMatches) {
  const std::vector<Mark> missing{{"navigator", "fzm/nav/status", "r1", 1},
                                  {"sim", "fzm/mobile/state", "r1", 7}};
  const auto matched = [](std::string_view topic) { return topic == "fzm/nav/status" ? 0u : 2u; };
  EXPECT_EQ(fzm::lockstep::describe_missing(missing, matched),
            "fzm/nav/status from navigator (key 'r1', seq 1; this reader matches 0 writer(s)), "
            "fzm/mobile/state from sim (key 'r1', seq 7; this reader matches 2 writer(s))");
  EXPECT_EQ(fzm::lockstep::describe_missing({}, matched), "");
}

TEST(HeldInputs, ReleasesWhatTheManifestCoversInCanonicalOrderAndHoldsTheRest) {
  HeldInputs<std::string> in(rank);
  // Interleaved on purpose: DDS orders one writer's samples, not two writers'.
  in.push("state6", "state", "r1", {"sim", 6, 7});
  in.push("goal@4", "goal", "r1", {"planner", 4, 1});
  in.push("user", "goal", "r1", {"", 0, 0});  // not a participant: counts on arrival
  in.push("goal@5", "goal", "r1", {"planner", 5, 2});
  in.push("goal@6", "goal", "r1", {"planner", 6, 3});  // written answering step 6: not yet
  in.push("world6", "world", "", {"sim", 6, 4});
  const Manifest m({"planner"},
                   {{"planner", "goal", "r1", 2}, {"sim", "state", "r1", 7}, {"sim", "world", "", 4}});
  EXPECT_EQ(in.release(m), (std::vector<std::string>{"goal@4", "goal@5", "world6", "state6", "user"}));
  EXPECT_EQ(in.size(), 1u);
  const Manifest next({"planner"}, {{"planner", "goal", "r1", 3}});
  EXPECT_EQ(in.release(next), (std::vector<std::string>{"goal@6"}));
  EXPECT_EQ(in.size(), 0u);
}

TEST(HeldInputs, ARepeatedSampleIsKeptOnce) {
  HeldInputs<std::string> in(rank);
  in.push("a", "goal", "r1", {"planner", 1, 1});
  in.push("a again", "goal", "r1", {"planner", 1, 1});    // a step's answer sent again
  in.push("older", "goal", "r1", {"planner", 0, 0 + 1});  // one writer delivers in order: a repeat
  in.push("u", "goal", "r1", {"", 0, 0});
  in.push("u again", "goal", "r1", {"", 0, 0});  // unstamped: each one counts
  EXPECT_EQ(in.size(), 3u);
  EXPECT_EQ(in.release_all(), (std::vector<std::string>{"a", "u", "u again"}));
}

TEST(HeldInputs, OfAKeepLastOneTopicOnlyTheNewestOfEachWriterAndKeyIsHandedOver) {
  // Two goals for r1 written answering one step: a reader may or may not
  // have seen the first (KEEP_LAST 1), so neither answer may depend on it.
  HeldInputs<std::string> in(rank, [](std::string_view topic) { return topic == "goal"; });
  in.push("goal a", "goal", "r1", {"planner", 4, 1});
  in.push("goal b", "goal", "r1", {"planner", 4, 2});
  in.push("goal r2", "goal", "r2", {"planner", 4, 1});
  in.push("world 1", "world", "", {"sim", 5, 1});
  in.push("world 2", "world", "", {"sim", 5, 2});  // a deep topic: both count
  in.push("user a", "goal", "r1", {"", 0, 0});
  in.push("user b", "goal", "r1", {"", 0, 0});  // unstamped: each one counts
  const Manifest m({"planner"},
                   {{"planner", "goal", "r1", 2}, {"planner", "goal", "r2", 1}, {"sim", "world", "", 2}});
  EXPECT_EQ(in.release(m),
            (std::vector<std::string>{"goal b", "goal r2", "world 1", "world 2", "user a", "user b"}));
}

}  // namespace

using fzm::lockstep::AwaitedStreams;
using namespace std::chrono_literals;

TEST(AwaitedStreams, NothingIsAwaitedBeforeAKeyIsSeen) {
  AwaitedStreams streams(1s);
  const auto t0 = AwaitedStreams::Clock::time_point{};
  EXPECT_FALSE(streams.check(5, t0).wait);
  EXPECT_TRUE(streams.awaited().empty());
}

TEST(AwaitedStreams, StepKWaitsForTheSampleOfStepKMinusOne) {
  AwaitedStreams streams(1s);
  const auto t0 = AwaitedStreams::Clock::time_point{};
  streams.seen("r1", 3);
  EXPECT_FALSE(streams.check(4, t0).wait);  // step 3's sample is there
  EXPECT_TRUE(streams.check(5, t0).wait);   // step 4's is not yet
  EXPECT_TRUE(streams.check(5, t0 + 900ms).wait);
  streams.seen("r1", 4);
  const auto answer = streams.check(5, t0 + 950ms);
  EXPECT_FALSE(answer.wait);
  EXPECT_TRUE(answer.late.empty());
  EXPECT_EQ(streams.gave_up(), 0u);
}

TEST(AwaitedStreams, AStoppedSourceCostsOneWaitNotOnePerStep) {
  AwaitedStreams streams(1s);
  const auto t0 = AwaitedStreams::Clock::time_point{};
  streams.seen("r1", 9);
  streams.seen("r2", 9);
  streams.seen("r2", 10);
  EXPECT_TRUE(streams.check(11, t0).wait);  // r1's step 10 is missing
  const auto answer = streams.check(11, t0 + 1s);
  EXPECT_FALSE(answer.wait);
  EXPECT_EQ(answer.late, std::vector<std::string>{"r1"});
  EXPECT_EQ(streams.awaited(), std::vector<std::string>{"r2"});
  // r1 is no longer awaited; r2 still is.
  streams.seen("r2", 11);
  EXPECT_FALSE(streams.check(12, t0 + 1s).wait);
  EXPECT_TRUE(streams.check(13, t0 + 1s).wait);
  EXPECT_EQ(streams.gave_up(), 1u);
}

TEST(AwaitedStreams, AForgottenKeyIsAwaitedAgainOnceItComesBack) {
  AwaitedStreams streams(500ms);
  const auto t0 = AwaitedStreams::Clock::time_point{};
  streams.seen("r1", 1);
  EXPECT_TRUE(streams.check(3, t0).wait);
  EXPECT_FALSE(streams.check(3, t0 + 500ms).wait);
  EXPECT_FALSE(streams.check(4, t0 + 600ms).wait);  // forgotten: no wait
  streams.seen("r1", 4);
  EXPECT_FALSE(streams.check(5, t0 + 700ms).wait);
  EXPECT_TRUE(streams.check(6, t0 + 700ms).wait);  // awaited again
  // The wait of a new step starts at its own first check.
  EXPECT_TRUE(streams.check(6, t0 + 1100ms).wait);
  EXPECT_FALSE(streams.check(6, t0 + 1200ms).wait);
  EXPECT_EQ(streams.gave_up(), 2u);
}
