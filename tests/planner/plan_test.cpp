#include "fzm/planner/planner.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <numbers>

#include "chapter_plans.hpp"
#include "fzm/geometry/polygon.hpp"

namespace fzm::planner {
namespace {

using ::testing::ElementsAre;
using ::testing::ElementsAreArray;
using ::testing::HasSubstr;

const std::string kOfficeMap = std::string(FZM_SOURCE_DIR) + "/scenarios/office/map.yaml";

class OfficePlans : public ::testing::Test {
 protected:
  OfficePlans() : map_(std::make_shared<const TopologicalMap>(load_map(kOfficeMap))), planner_(map_) {}

  std::vector<std::string> steps(std::string_view from, std::string_view to,
                                 const std::vector<std::string>& blocked = {}) {
    const auto r = planner_.plan(from, to, blocked);
    if (!r) {
      ADD_FAILURE() << r.error().message;
      return {};
    }
    return names(r.value().steps);
  }

  // "<verb> <object>", the chapter's verbs (fzm plan's lines).
  static std::vector<std::string> names(const std::vector<PlanStep>& steps) {
    std::vector<std::string> out;
    const std::vector<Verb> verbs = chapter_verbs(steps);
    for (std::size_t i = 0; i < steps.size(); ++i)
      out.push_back(std::string(to_string(verbs[i])) + " " + steps[i].object);
    return out;
  }

  std::string prose(std::string_view from, std::string_view to) {
    const auto r = planner_.plan(from, to);
    if (!r) {
      ADD_FAILURE() << r.error().message;
      return {};
    }
    return plan_prose(r.value().steps, *map_);
  }

  std::shared_ptr<const TopologicalMap> map_;
  TopologicalPlanner planner_;
};

// The chapter's §5.3 plans, from the shipped map.
TEST_F(OfficePlans, Experiment1CorridorC1ToTheDeskInR2) {
  EXPECT_THAT(steps("start_c1", "R2/desk"),
              ElementsAre("follow-corridor C1", "traverse-junction J1", "follow-corridor C2",
                          "get-close-to D4", "cross D4", "traverse-room R2", "get-close-to desk"));
}

TEST_F(OfficePlans, Experiment2RoomR1ToAPlaceInC1) {
  EXPECT_THAT(steps("R1/start_r1", "C1/c1_goal"),
              ElementsAre("traverse-room R1", "get-close-to D1", "cross D1", "reverse-junction J1",
                          "follow-corridor C1", "get-close-to c1_goal"));
}

TEST_F(OfficePlans, Experiments3And4RoomR1ToTheBookcaseInR4) {
  // D1 opens onto C2 as well as J1 (a door onto two sectors): 8 steps, no junction.
  EXPECT_THAT(steps("start_r1", "R4/bookcase"),
              ElementsAre("traverse-room R1", "get-close-to D1", "cross D1", "traverse-corridor C2",
                          "get-close-to D7", "cross D7", "traverse-room R4", "get-close-to bookcase"));
}

// The chapter's sentences (§5.3, /work/shared/seed/000_f32e7f5462e9febe.txt),
// with its subscripts written out ($C_1$ -> C1). Compared word for word,
// modulo hyphenation ("get-close-to" and "get close to" are the same words)
// and punctuation; experiments 1, 3 and 4 also character for character.
using namespace chapter_text;

TEST(ChapterWords, WordsIgnoreHyphensAndPunctuation) {
  EXPECT_EQ(words("get close to the desk."), words("get-close-to the desk"));
  EXPECT_NE(words("then get-close-to door D7"), words("get-close-to door D7"));
  EXPECT_NE(words("traverse corridor C2"), words("follow corridor C2"));
}

TEST_F(OfficePlans, Experiment1InTheChaptersWords) {
  EXPECT_EQ(prose("start_c1", "R2/desk"), kChapterExperiment1);
}

TEST_F(OfficePlans, Experiment2InTheChaptersWords) {
  const std::string got = prose("R1/start_r1", "C1/c1_goal");
  EXPECT_EQ(words(got), words(kChapterExperiment2)) << got;
  // The one difference: the chapter has no comma before "and finally" here (it has in 1 and 3).
  EXPECT_EQ(
      got,
      "first traverse room R1 up to door D1, get-close-to door D1, then cross it, then reverse junction J1, "
      "then follow corridor C1, and finally get-close-to goal position.");
}

TEST_F(OfficePlans, Experiments3And4InTheChaptersWords) {
  EXPECT_EQ(prose("start_r1", "R4/bookcase"), kChapterExperiments3And4);
}

TEST_F(OfficePlans, FollowAndTraverseAreDecidedByTheNeighbouringSteps) {
  // C2 entered through D1 and left through D5 (D7 blocked): door to door, traversed.
  const auto d7 = planner_.plan("start_r1", "R4/bookcase", {"D7"});
  ASSERT_TRUE(d7);
  EXPECT_EQ(names(d7.value().steps)[3], "traverse-corridor C2");
  // C2 entered from J1 (exp. 1): followed. C1 left at J1 (exp. 1) and entered from it (exp. 2): followed.
  EXPECT_EQ(steps("start_c1", "desk")[0], "follow-corridor C1");
  EXPECT_EQ(steps("start_c1", "desk")[2], "follow-corridor C2");
  // J1 entered from a corridor: traversed; through a door: reversed. C2's
  // start in the corridor, out by a door, is traversed.
  EXPECT_THAT(steps("C2@2,1", "C1/c1_goal"), ElementsAre("follow-corridor C2", "traverse-junction J1",
                                                         "follow-corridor C1", "get-close-to c1_goal"));
  EXPECT_THAT(steps("C2@2,1", "R2/desk"), ElementsAre("traverse-corridor C2", "get-close-to D4", "cross D4",
                                                      "traverse-room R2", "get-close-to desk"));
  // A pose goal and a place not named after furniture are the chapter's "goal position".
  EXPECT_EQ(
      prose("start_r1", "C1@2.5,1"),
      "first traverse room R1 up to door D1, get-close-to door D1, then cross it, then reverse junction J1, "
      "then follow corridor C1, and finally get-close-to goal position.");
  // Both in one room: one step and the goal.
  EXPECT_EQ(prose("start_r1", "R1@6,3"), "first traverse room R1, and finally get-close-to goal position.");
}

// D1's far face touches J1 and C2 at one point: from J1 to C2 beside it the
// way is O2, never through D1 into R1 and straight out again (which the
// Euclidean costs would make 0.46 m against 3.35 m through O2's centre).
TEST_F(OfficePlans, NoRoutePassesTheDoorOntoTwoSectorsTwice) {
  EXPECT_THAT(steps("J1@1.9,3.9", "C2@-1.7,2.9"),
              ElementsAre("traverse-junction J1", "follow-corridor C2", "get-close-to C2@-1.7,2.9"));
  // R1's in-sector edges still reach D1 from both far sides and leave to both.
  EXPECT_EQ(steps("J1@1.9,3.9", "R1")[2], "cross D1");
  EXPECT_EQ(steps("C2@-1.7,2.9", "R1")[2], "cross D1");
}

TEST_F(OfficePlans, WithD7BlockedTheRouteGoesThroughR3) {
  const auto r = planner_.plan("start_r1", "R4/bookcase", {"D7"});
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_THAT(r.value().blocked_gateways, ElementsAre("D7"));
  std::vector<std::string> got;
  got = names(r.value().steps);
  EXPECT_THAT(got, ElementsAre("traverse-room R1", "get-close-to D1", "cross D1", "traverse-corridor C2",
                               "get-close-to D5", "cross D5", "traverse-room R3", "get-close-to D6",
                               "cross D6", "traverse-room R4", "get-close-to bookcase"));
  // docs/office.md: 4.61 + 10.44 + 5.66 + 11.01.
  EXPECT_NEAR(r.value().total_cost_m,
              std::hypot(3.5, 3.0) + std::hypot(10.0, 3.0) + std::hypot(4.0, 4.0) + std::hypot(4.6, 10.0),
              1e-9);
}

TEST_F(OfficePlans, CostsAreTheFloorPlansRouteLengths) {
  // docs/office.md: 16.42 for experiment 1, 25.55 for experiment 3.
  const auto e1 = planner_.plan("start_c1", "desk");
  ASSERT_TRUE(e1);
  const double expected1 = 5.0 + 2.5 + std::hypot(5.0, 0.5) + 3.9;
  EXPECT_NEAR(e1.value().total_cost_m, expected1, 1e-9);
  double sum = 0;
  for (const PlanStep& s : e1.value().steps) sum += s.cost_m;
  EXPECT_NEAR(sum, e1.value().total_cost_m, 1e-9);
  const auto e3 = planner_.plan("start_r1", "bookcase");
  ASSERT_TRUE(e3);
  EXPECT_NEAR(e3.value().total_cost_m, std::hypot(3.5, 3.0) + std::hypot(14.0, 2.0) + std::hypot(4.6, 5.0),
              1e-9);
}

TEST_F(OfficePlans, StepTargetsAreInTheStepsSectorFrame) {
  const auto r = planner_.plan("start_c1", "desk");
  ASSERT_TRUE(r);
  const auto& s = r.value().steps;
  ASSERT_EQ(s.size(), 7u);
  for (const PlanStep& step : s) {
    SCOPED_TRACE(step.object);
    // Inside, or on the outline (an opening's centre; point_in_polygon() may go either way there).
    const auto& outline = map_->sectors()[step.sector].outline;
    EXPECT_TRUE(point_in_polygon(step.target.position(), outline) ||
                distance_to_boundary(outline, step.target.position()) < 1e-9);
  }
  // follow-corridor C1 ends on opening O1 (C1 frame (6, 1)), heading out of C1 (north = C1's +x).
  EXPECT_EQ(map_->sectors()[s[0].sector].id, "C1");
  EXPECT_NEAR(s[0].target.x, 6.0, 1e-9);
  EXPECT_NEAR(s[0].target.y, 1.0, 1e-9);
  EXPECT_NEAR(s[0].target.theta, 0.0, 1e-9);
  // follow-corridor C2 ends 1 m in front of D4 (C2 (4, 2)), facing it (north).
  EXPECT_NEAR(s[2].target.x, 4.0, 1e-9);
  EXPECT_NEAR(s[2].target.y, 1.0, 1e-9);
  EXPECT_NEAR(s[2].target.theta, std::numbers::pi / 2, 1e-9);
  // get-close-to D4: 0.5 m in front; cross D4: 0.6 m into R2, in R2's frame.
  EXPECT_NEAR(s[3].target.y, 1.5, 1e-9);
  EXPECT_EQ(map_->sectors()[s[4].sector].id, "R2");
  EXPECT_NEAR(s[4].target.x, 4.0, 1e-9);
  EXPECT_NEAR(s[4].target.y, 0.6, 1e-9);
  // traverse-room R2 ends 1 m before the desk's place; get-close-to desk ends on it.
  EXPECT_NEAR(s[5].target.y, 2.9, 1e-9);
  EXPECT_NEAR(s[6].target.x, 4.0, 1e-9);
  EXPECT_NEAR(s[6].target.y, 3.9, 1e-9);
  EXPECT_NEAR(s[6].target.theta, std::numbers::pi / 2, 1e-9);
}

TEST_F(OfficePlans, RequestsBySectorAndByPose) {
  // A sector with a default place goes there; one without goes to its outline's centroid.
  EXPECT_THAT(steps("start_r1", "R2"),
              ElementsAre("traverse-room R1", "get-close-to D1", "cross D1", "traverse-corridor C2",
                          "get-close-to D4", "cross D4", "traverse-room R2", "get-close-to desk"));
  const auto c1 = resolve_location(*map_, "C1");
  ASSERT_TRUE(c1);
  EXPECT_EQ(c1.value().id, "C1");
  EXPECT_NEAR(c1.value().pose.x, 3.0, 1e-12);
  EXPECT_NEAR(c1.value().pose.y, 1.0, 1e-12);
  const auto pose = resolve_location(*map_, "C1@2.5,1,90");
  ASSERT_TRUE(pose) << pose.error().message;
  EXPECT_EQ(pose.value().id, "C1@2.5,1,90");
  EXPECT_NEAR(pose.value().pose.theta, std::numbers::pi / 2, 1e-12);
  EXPECT_THAT(steps("start_r1", "C1@2.5,1"),
              ElementsAre("traverse-room R1", "get-close-to D1", "cross D1", "reverse-junction J1",
                          "follow-corridor C1", "get-close-to C1@2.5,1"));
}

TEST_F(OfficePlans, StartAndGoalInOneSector) {
  EXPECT_THAT(steps("R4@1,1", "bookcase"), ElementsAre("traverse-room R4", "get-close-to bookcase"));
}

TEST_F(OfficePlans, BadRequestsSayWhy) {
  const auto wrong_sector = resolve_location(*map_, "R3/desk");
  ASSERT_FALSE(wrong_sector);
  EXPECT_THAT(wrong_sector.error().message, HasSubstr("desk is in sector R2, not R3"));
  EXPECT_THAT(resolve_location(*map_, "R9/desk").error().message, HasSubstr("no sector 'R9'"));
  EXPECT_THAT(resolve_location(*map_, "sofa").error().message, HasSubstr("unknown place 'sofa'"));
  EXPECT_THAT(resolve_location(*map_, "D4").error().message, HasSubstr("is a gateway"));
  EXPECT_THAT(resolve_location(*map_, "C1@50,1").error().message, HasSubstr("outside sector C1"));
  for (const char* bad : {"C1@", "C1@1", "C1@1,x", "C1@1,2,3,4", "C1@1,,2", "Q@1,1"}) {
    SCOPED_TRACE(bad);
    EXPECT_FALSE(resolve_location(*map_, bad));
  }
  const auto gw = planner_.plan("start_r1", "desk", {"D99"});
  ASSERT_FALSE(gw);
  EXPECT_EQ(gw.error().code, PlanError::Code::kUnknownGateway);
}

TEST_F(OfficePlans, NoRouteWhenOnlyBlockedGatewaysConnect) {
  // D1 is R1's only door.
  const auto r = planner_.plan("start_r1", "desk", {"D1"});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, PlanError::Code::kNoRoute);
  EXPECT_THAT(r.error().message, HasSubstr("no route from start_r1 (sector R1) to desk (sector R2)"));
  EXPECT_THAT(r.error().message, HasSubstr("every route crosses a blocked gateway (blocked: D1"));
  const auto r4 = planner_.plan("start_r1", "bookcase", {"D6", "D7"});
  ASSERT_FALSE(r4);
  EXPECT_THAT(r4.error().message, HasSubstr("blocked: D6, D7; the shortest route would cross D7"));
}

TEST(PlannerNoRoute, DisconnectedSectorAndDoorClosedInTheMap) {
  const std::string text = R"(sectors:
  - {id: A, kind: room, outline: [[0, 0], [4, 0], [4, 3], [0, 3]]}
  - {id: B, kind: room, outline: [[0, 0], [4, 0], [4, 3], [0, 3]]}
  - {id: Z, kind: room, outline: [[0, 0], [4, 0], [4, 3], [0, 3]]}
gateways:
  - id: D
    kind: door
    width: 1.0
    open: false
    sides:
      - {sector: A, x: 4, y: 1.5, theta_deg: 180}
      - {sector: B, x: 0, y: 1.5, theta_deg: 0}
)";
  const TopologicalPlanner planner(std::make_shared<const TopologicalMap>(parse_map(text, "t.yaml")));
  const auto z = planner.plan("A", "Z");
  ASSERT_FALSE(z);
  EXPECT_THAT(z.error().message, HasSubstr("no chain of gateways connects sector A to sector Z"));
  const auto b = planner.plan("A", "B");
  ASSERT_FALSE(b);
  EXPECT_THAT(b.error().message, HasSubstr("every route crosses a blocked gateway (blocked: D;"));
}

TEST(PlannerCosts, DoorPenaltyPrefersOpenings) {
  // Two ways from A to C: one door straight (4 m) or two openings round B (6 m).
  const std::string text = R"(sectors:
  - {id: A, kind: room, outline: [[0, 0], [2, 0], [2, 2], [0, 2]]}
  - {id: B, kind: corridor, outline: [[0, 0], [2, 0], [2, 4], [0, 4]]}
  - {id: C, kind: room, outline: [[0, 0], [2, 0], [2, 2], [0, 2]]}
gateways:
  - {id: D, kind: door, width: 1, sides: [{sector: A, x: 1, y: 2, theta_deg: -90}, {sector: C, x: 1, y: 0, theta_deg: 90}]}
  - {id: O, kind: opening, width: 1, sides: [{sector: A, x: 2, y: 1, theta_deg: 180}, {sector: B, x: 0, y: 1, theta_deg: 0}]}
  - {id: P, kind: opening, width: 1, sides: [{sector: B, x: 0, y: 3, theta_deg: 0}, {sector: C, x: 2, y: 1, theta_deg: 180}]}
)";
  auto map = std::make_shared<const TopologicalMap>(parse_map(text, "t.yaml"));
  auto names = [](const Plan& p) {
    std::vector<std::string> out;
    for (const auto& s : p.steps) out.push_back(std::string(to_string(s.action)) + " " + s.object);
    return out;
  };
  const TopologicalPlanner plain(map);
  EXPECT_THAT(names(plain.plan("A@1,1", "C@1,1").value()),
              ElementsAreArray(
                  {"traverse-room A", "get-close-to D", "cross D", "traverse-room C", "get-close-to C@1,1"}));
  const TopologicalPlanner penalised(map, {}, std::make_shared<EuclideanCost>(5.0));
  EXPECT_THAT(
      names(penalised.plan("A@1,1", "C@1,1").value()),
      ElementsAreArray({"traverse-room A", "follow-corridor B", "traverse-room C", "get-close-to C@1,1"}));
}

}  // namespace
}  // namespace fzm::planner
