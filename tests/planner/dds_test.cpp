// fzm-planner as a process, over DDS. Its contract, per role (the whole
// planner and each level alone), is the conformance kit's clauses
// (common/conform/src/planner.cpp, docs/conformance.md), run here one test
// per clause against the project's fzm-planner (FZM_PLANNER_BIN for a
// replacement). The tests below it are the project's own: the office map's
// closed-door replan with both levels in one process, the two levels as two
// processes, and `fzm goal` following a mission; the kit's FakeRobots plays
// the simulator and the navigator.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include <poll.h>
#include <unistd.h>

#include "fzm/conform/fake_robots.hpp"
#include "fzm/process/child.hpp"
#include "fzm/testing/conform.hpp"
#include "fzm/testing/harness.hpp"

namespace fzm::planner {
namespace {

using namespace std::chrono_literals;
using conform::FakeRobots;
using fzm::testing::command_for;
using ::testing::HasSubstr;

// The clauses of `role` but those in `skip`. fzm-planner runs one service
// loop whatever its --level, so its exit and heartbeat clauses, and the
// topological level's handling of an unknown place, are checked once, under
// PlannerContract, to keep the suite's time down; `fzm conform
// planner-topological|planner-geometric` runs every clause of its role.
std::vector<std::string> clause_ids_but(const std::string& role, const std::vector<std::string>& skip) {
  std::vector<std::string> out;
  for (const auto& id : fzm::testing::clause_ids(role))
    if (std::find(skip.begin(), skip.end(), id) == skip.end()) out.push_back(id);
  return out;
}
const std::vector<std::string> kOncePerProcess{"exit.clock-end", "exit.sigterm", "heartbeat"};

class PlannerContract : public fzm::testing::ClauseTest {};
TEST_P(PlannerContract, Holds) {
  expect_clause_holds("planner", "fzm-planner");
}
INSTANTIATE_TEST_SUITE_P(Clauses, PlannerContract, ::testing::ValuesIn(fzm::testing::clause_ids("planner")),
                         fzm::testing::clause_test_name);

class TopologicalPlannerContract : public fzm::testing::ClauseTest {};
TEST_P(TopologicalPlannerContract, Holds) {
  expect_clause_holds("planner-topological", "fzm-planner", {"--level", "topological"});
}
INSTANTIATE_TEST_SUITE_P(Clauses, TopologicalPlannerContract,
                         ::testing::ValuesIn(clause_ids_but("planner-topological",
                                                            {"exit.clock-end", "exit.sigterm", "heartbeat",
                                                             "mission.unknown-place"})),
                         fzm::testing::clause_test_name);

class GeometricPlannerContract : public fzm::testing::ClauseTest {};
TEST_P(GeometricPlannerContract, Holds) {
  expect_clause_holds("planner-geometric", "fzm-planner", {"--level", "geometric"});
}
INSTANTIATE_TEST_SUITE_P(Clauses, GeometricPlannerContract,
                         ::testing::ValuesIn(clause_ids_but("planner-geometric", kOncePerProcess)),
                         fzm::testing::clause_test_name);

const std::string kMap = std::string(FZM_SOURCE_DIR) + "/scenarios/office/map.yaml";

std::vector<std::string> names(const msg::Plan& p) {
  std::vector<std::string> out;
  for (const auto& s : p.steps()) {
    static const char* const kVerb[] = {"follow-corridor", "traverse-junction", "traverse-room",
                                        "get-close-to", "cross"};
    out.push_back(std::string(kVerb[static_cast<int>(s.action())]) + " " + s.object_id());
  }
  return out;
}

struct PlannerDds : ::testing::Test {
  fzm::testing::DomainLease domain;
  fzm::testing::ProcessGroup procs{domain.id()};
  FakeRobots fake{domain.id()};

  void start(std::vector<std::string> extra = {}, const std::string& name = "planner") {
    std::vector<std::string> args{"--map", kMap};
    args.insert(args.end(), extra.begin(), extra.end());
    procs.start(name, command_for("fzm-planner", args));
  }
  void ready() { ASSERT_TRUE(fake.wait_matched(30s)) << "the planner did not match the contract's topics"; }
};

// D7 closes on the world topic while the robot is in C2: blocked, replanned
// through D5, R3, D6 and arrived.
TEST_F(PlannerDds, ClosedDoorReplansAndArrivesByAnotherRoute) {
  start();
  fake.add_robot("r1", 2.5, 13.0, 0.0);
  ready();
  fake.tick();
  fake.request("r1", 1, "R4/bookcase");
  bool closed = false;
  ASSERT_TRUE(fake.run([&] { return fake.ended("r1"); },
                       [&] {
                         if (!closed && fake.pose("r1").x > 10.0) {
                           closed = true;
                           fake.set_gateway("D7", false);
                         }
                       },
                       60s));
  const auto last = fake.last_status("r1");
  ASSERT_EQ(last->state(), msg::MISSION_ARRIVED) << last->reason();
  EXPECT_EQ(last->replans(), 1u);
  std::lock_guard lock(fake.mutex);
  ASSERT_EQ(fake.plans["r1"].size(), 2u);
  const auto& replan = fake.plans["r1"].back();
  EXPECT_EQ(replan.revision(), 2u);
  EXPECT_THAT(names(replan), ::testing::ElementsAre("follow-corridor C2", "get-close-to D5", "cross D5",
                                                    "traverse-room R3", "get-close-to D6", "cross D6",
                                                    "traverse-room R4", "get-close-to bookcase"));
  EXPECT_THAT(std::vector<std::string>(replan.blocked_gateways().begin(), replan.blocked_gateways().end()),
              ::testing::Contains("D7"));
  bool blocked = false;
  for (const auto& s : fake.steps["r1"]) {
    if (s.state() != msg::STEP_BLOCKED) continue;
    blocked = true;
    EXPECT_EQ(s.blocked_gateway(), "D7");
    EXPECT_EQ(s.sector(), "C2");
    EXPECT_EQ(s.revision(), 1u);
  }
  EXPECT_TRUE(blocked);
  // The robot never went through the closed D7 (centre (20, 8)).
  for (const auto& [x, y] : fake.path["r1"])
    EXPECT_FALSE(std::abs(x - 20.0) < 0.4 && std::abs(y - 8.0) < 1.0);
}

// The two levels as two processes: each can be replaced alone.
TEST_F(PlannerDds, LevelsRunAsSeparateProcesses) {
  start({"--level", "topological"}, "topological");
  start({"--level", "geometric"}, "geometric");
  fake.add_robot("r1", 2.5, 13.0, 0.0);
  ready();
  fake.tick();
  fake.request("r1", 1, "C1/c1_goal");
  ASSERT_TRUE(fake.run([&] { return fake.ended("r1"); }, [] {}, 60s));
  const auto last = fake.last_status("r1");
  ASSERT_EQ(last->state(), msg::MISSION_ARRIVED) << last->reason();
  EXPECT_LE(std::hypot(fake.pose("r1").x - 7.0, fake.pose("r1").y - 2.5), 0.4);
}

// `fzm goal` against the planner: prints the plan and the progress, exit 0 on arrival.
TEST_F(PlannerDds, FzmGoalFollowsTheMissionToArrival) {
  start();
  fake.add_robot("r1", 7.0, 1.0, 1.5707963);
  ready();
  fake.tick();
  auto& goal = procs.start("goal", command_for("fzm", {"goal", "r1", "R2/desk", "--timeout", "60"}), {},
                           process::Output::kPipe);
  std::string output;
  std::optional<process::ExitStatus> status;
  ASSERT_TRUE(fake.run(
      [&] {
        pollfd p{goal.stdout_fd(), POLLIN, 0};
        while (::poll(&p, 1, 0) > 0 && (p.revents & POLLIN)) {
          char buf[4096];
          const ssize_t n = ::read(goal.stdout_fd(), buf, sizeof buf);
          if (n <= 0) break;
          output.append(buf, static_cast<std::size_t>(n));
        }
        status = goal.poll();
        return status.has_value();
      },
      [] {}, 90s));
  EXPECT_EQ(status->shell_code(), 0) << output;
  EXPECT_THAT(output, HasSubstr("cross D4"));
  EXPECT_THAT(output, HasSubstr("get-close-to desk"));
  EXPECT_THAT(output, HasSubstr("arrived"));
}

// Lockstep: a step whose manifest lists an input that never comes is not
// answered, and the planner says which input it waits for and how many
// writers its reader of that topic matches (docs/deploy.md, "A pair that
// never matches": 0 there).
TEST(PlannerLockstep, NamesTheInputAStepStillWaitsFor) {
  fzm::testing::DomainLease domain;
  fzm::testing::ProcessGroup procs{domain.id()};
  FakeRobots fake{domain.id(), FakeRobots::Target::kBoth, FakeRobots::Protocol::kLockstep};
  fake.add_robot("r1", 2.5, 13.0, 0.0);
  auto& planner =
      procs.start("planner", command_for("fzm-planner", {"--map", kMap}), {}, process::Output::kPipe);
  ASSERT_TRUE(fake.wait_matched(30s)) << "the planner did not match the contract's topics";
  ASSERT_TRUE(fake.lockstep_step(0, 10s)) << "step 0 (nothing listed) was not acknowledged";
  fake.list_output({"navigator", std::string(dds::topics::kNavStatus.spec.name), "r1", 1});
  EXPECT_FALSE(fake.lockstep_step(1, 4s)) << "step 1 was answered without the status its manifest lists";
  std::vector<std::string> log;
  ASSERT_TRUE(fzm::testing::wait_for_log(planner, "still waiting", 5s, &log))
      << "no word of the missing input in the planner's log";
  EXPECT_THAT(log.back(), HasSubstr("planner: step 1: still waiting after 2.0 s for fzm/nav/status from "
                                    "navigator (key 'r1', seq 1; this reader matches 1 writer(s))"));
}

}  // namespace
}  // namespace fzm::planner
