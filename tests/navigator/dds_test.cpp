// fzm-navigator as a process, over DDS, against its contract
// (docs/navigator.md, "Contract"): each clause of the conformance kit
// (common/conform, the same clauses `fzm conform navigator` runs) is one
// test. Runs against a replacement too: FZM_NAVIGATOR_BIN="my-navigator --flag".
// The test after them is the project's own.
#include <gmock/gmock.h>

#include "fzm/conform/fake_sim.hpp"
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

}  // namespace
}  // namespace fzm::navigator
