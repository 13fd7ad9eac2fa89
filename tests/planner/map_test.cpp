#include "fzm/planner/map.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>

namespace fzm::planner {
namespace {

using ::testing::HasSubstr;

const std::string kOfficeMap = std::string(FZM_SOURCE_DIR) + "/scenarios/office/map.yaml";

// Two rooms joined by a door: the smallest valid map, edited by each error test.
const std::string kTwoRooms = R"(name: two
sectors:
  - id: A
    kind: room
    outline: [[0, 0], [4, 0], [4, 3], [0, 3]]
  - id: B
    kind: corridor
    outline: [[0, 0], [4, 0], [4, 3], [0, 3]]
gateways:
  - id: D
    kind: door
    width: 1.0
    sides:
      - {sector: A, x: 4, y: 1.5, theta_deg: 180}
      - {sector: B, x: 0, y: 1.5, theta_deg: 0}
places:
  - {id: p, sector: B, x: 2, y: 1}
)";

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

MapError expect_error(const std::string& text) {
  try {
    parse_map(text, "test.yaml");
  } catch (const MapError& e) {
    return e;
  }
  ADD_FAILURE() << "no MapError for:\n" << text;
  return MapError("", 0, "", "");
}

TEST(PlannerMap, ValidMinimalMapParses) {
  const TopologicalMap m = parse_map(kTwoRooms, "test.yaml");
  EXPECT_EQ(m.name(), "two");
  ASSERT_EQ(m.sectors().size(), 2u);
  ASSERT_EQ(m.gateways().size(), 1u);
  EXPECT_EQ(m.gateways()[0].sides[1].sector, 1u);
  EXPECT_TRUE(m.gateways()[0].open);
  ASSERT_EQ(m.places().size(), 1u);
  EXPECT_EQ(m.places()[0].pose.theta, 0.0);
  EXPECT_EQ(m.sectors()[0].gateways, std::vector<std::size_t>{0});
}

// Issue 15: coordinates and sizes within 10 km (a typo such as 6e6 for 6),
// at their line.
TEST(PlannerMap, HugeCoordinatesAreRefusedAtTheirLine) {
  MapError e = expect_error(
      replace(kTwoRooms, "[[0, 0], [4, 0], [4, 3], [0, 3]]", "[[0, 0], [6e6, 0], [4, 3], [0, 3]]"));
  EXPECT_EQ(e.line(), 5) << e.what();
  EXPECT_EQ(e.field(), "sectors[0].outline[1][0]") << e.what();
  e = expect_error(
      replace(kTwoRooms, "{id: p, sector: B, x: 2, y: 1}", "{id: p, sector: B, x: 2, y: 1.3e301}"));
  EXPECT_EQ(e.field(), "places[0].y") << e.what();
  e = expect_error(replace(kTwoRooms, "width: 1.0", "width: 1e308"));
  EXPECT_EQ(e.field(), "gateways[0].width") << e.what();
}

// Found by tests/fuzz/fuzz_planner_map: a key that is not a name made the
// key check throw YAML::TypedBadConversion, not a MapError.
TEST(PlannerMap, AKeyThatIsNotANameIsAnErrorAtItsLine) {
  const MapError e = expect_error(
      replace(kTwoRooms, "  - {id: p, sector: B, x: 2, y: 1}", "  - {id: p, sector: B, x: 2, y: 1, [z]: 3}"));
  EXPECT_EQ(e.line(), 17) << e.what();
  EXPECT_THAT(e.what(), HasSubstr("expected a name as key"));
}

TEST(PlannerMap, ClockwiseOutlineIsStoredCounterClockwise) {
  const auto m =
      parse_map(replace(kTwoRooms, "[[0, 0], [4, 0], [4, 3], [0, 3]]", "[[0, 3], [4, 3], [4, 0], [0, 0]]"),
                "test.yaml");
  const auto& o = m.sectors()[0].outline;
  double twice = 0;
  for (std::size_t i = 0; i < o.size(); ++i)
    twice += o[i].x * o[(i + 1) % o.size()].y - o[(i + 1) % o.size()].x * o[i].y;
  EXPECT_GT(twice, 0.0);
}

TEST(PlannerMap, GatewayToMissingSectorNamesFileLineField) {
  const MapError e = expect_error(replace(kTwoRooms, "{sector: B, x: 0", "{sector: Q, x: 0"));
  EXPECT_EQ(e.file(), "test.yaml");
  EXPECT_EQ(e.line(), 15);
  EXPECT_EQ(e.field(), "gateways[0].sides[1].sector");
  EXPECT_THAT(e.what(), HasSubstr("test.yaml:15: gateways[0].sides[1].sector: no sector 'Q'"));
}

TEST(PlannerMap, DuplicateIdAcrossKindsIsRejected) {
  const MapError e = expect_error(replace(kTwoRooms, "{id: p,", "{id: A,"));
  EXPECT_EQ(e.line(), 17);
  EXPECT_EQ(e.field(), "places[0].id");
  EXPECT_THAT(e.what(), HasSubstr("duplicate id 'A' (already used by a sector at line 3)"));
  const MapError e2 = expect_error(replace(kTwoRooms, "id: B", "id: A"));
  EXPECT_EQ(e2.field(), "sectors[1].id");
  EXPECT_EQ(e2.line(), 6);
}

TEST(PlannerMap, PlaceInMissingSector) {
  const MapError e = expect_error(replace(kTwoRooms, "{id: p, sector: B", "{id: p, sector: R9"));
  EXPECT_EQ(e.line(), 17);
  EXPECT_EQ(e.field(), "places[0].sector");
  EXPECT_THAT(e.what(), HasSubstr("no sector 'R9'"));
}

TEST(PlannerMap, PlaceOutsideItsSector) {
  const MapError e = expect_error(replace(kTwoRooms, "x: 2, y: 1}", "x: 2, y: 7}"));
  EXPECT_EQ(e.field(), "places[0]");
  EXPECT_THAT(e.what(), HasSubstr("outside the outline of sector B"));
}

TEST(PlannerMap, UnknownFieldIsATypo) {
  const MapError e = expect_error(replace(kTwoRooms, "    width: 1.0", "    widht: 1.0"));
  EXPECT_EQ(e.line(), 12);
  EXPECT_EQ(e.field(), "gateways[0].widht");
  EXPECT_THAT(e.what(), HasSubstr("unknown key (expected one of: id, kind, width, open, sides)"));
  // yaml-cpp would keep one of the two silently.
  const MapError twice = expect_error(replace(kTwoRooms, "    width: 1.0", "    width: 1.0\n    width: 2.0"));
  EXPECT_EQ(twice.line(), 13);
  EXPECT_EQ(twice.field(), "gateways[0].width");
  EXPECT_THAT(twice.what(), HasSubstr("duplicate key"));
}

TEST(PlannerMap, MissingAndMistypedFields) {
  const MapError missing = expect_error(replace(kTwoRooms, "    width: 1.0\n", ""));
  EXPECT_EQ(missing.field(), "gateways[0].width");
  EXPECT_THAT(missing.what(), HasSubstr("missing"));
  const MapError nan = expect_error(replace(kTwoRooms, "width: 1.0", "width: wide"));
  EXPECT_EQ(nan.line(), 12);
  EXPECT_THAT(nan.what(), HasSubstr("expected a number, got 'wide'"));
  const MapError kind = expect_error(replace(kTwoRooms, "kind: corridor", "kind: hall"));
  EXPECT_EQ(kind.field(), "sectors[1].kind");
  const MapError sides =
      expect_error(replace(kTwoRooms, "      - {sector: B, x: 0, y: 1.5, theta_deg: 0}\n", ""));
  EXPECT_EQ(sides.field(), "gateways[0].sides");
  EXPECT_THAT(sides.what(), HasSubstr("expected 2 sides (or 3 for a door onto two sectors)"));
}

// A door onto two sectors: a near face (A) and a far face where B and C meet.
TEST(PlannerMap, ADoorMayOpenOntoTwoSectors) {
  const std::string three = replace(
      replace(kTwoRooms, "    outline: [[0, 0], [4, 0], [4, 3], [0, 3]]\ngateways:",
              "    outline: [[0, 0], [4, 0], [4, 1.5], [0, 1.5]]\n  - id: C\n    kind: junction\n"
              "    outline: [[0, 1.5], [4, 1.5], [4, 3], [0, 3]]\ngateways:"),
      "      - {sector: B, x: 0, y: 1.5, theta_deg: 0}\n",
      "      - {sector: B, x: 0, y: 1.5, theta_deg: 10}\n      - {sector: C, x: 0, y: 1.5, theta_deg: 10}\n");
  const TopologicalMap m = parse_map(three, "three.yaml");
  ASSERT_EQ(m.gateways()[0].sides.size(), 3u);
  EXPECT_EQ(m.gateways()[0].side_in(2), 2);  // C
  EXPECT_EQ(m.sectors()[2].gateways.size(), 1u);
  // The far face's heading (10 deg) points into C only: B's side is accepted
  // because the probe lies in the far face's other sector.
  const MapError opening = expect_error(replace(three, "kind: door", "kind: opening"));
  EXPECT_EQ(opening.field(), "gateways[0].sides");
  EXPECT_THAT(opening.what(), HasSubstr("only a door may have 3 sides"));
  const MapError twice = expect_error(replace(three, "{sector: C, x: 0", "{sector: B, x: 0"));
  EXPECT_THAT(twice.what(), HasSubstr("two sides are in sector B"));
  const MapError outward = expect_error(replace(three, "{sector: C, x: 0, y: 1.5, theta_deg: 10}",
                                                "{sector: C, x: 0, y: 1.5, theta_deg: 180}"));
  EXPECT_EQ(outward.field(), "gateways[0].sides[1].theta_deg");  // B's probe was in C only
  EXPECT_THAT(outward.what(), HasSubstr("must point into sector B (or C)"));
}

TEST(PlannerMap, GatewayMustSitOnTheOutlineAndFaceInwards) {
  const MapError off =
      expect_error(replace(kTwoRooms, "{sector: A, x: 4, y: 1.5", "{sector: A, x: 3, y: 1.5"));
  EXPECT_EQ(off.field(), "gateways[0].sides[0]");
  EXPECT_THAT(off.what(), HasSubstr("from the outline of sector A"));
  const MapError out = expect_error(replace(kTwoRooms, "y: 1.5, theta_deg: 180}", "y: 1.5, theta_deg: 0}"));
  EXPECT_EQ(out.field(), "gateways[0].sides[0].theta_deg");
  EXPECT_THAT(out.what(), HasSubstr("must point into sector A"));
}

TEST(PlannerMap, GatewayBetweenOneSectorAndItself) {
  const MapError e = expect_error(replace(kTwoRooms, "{sector: B, x: 0, y: 1.5, theta_deg: 0}",
                                          "{sector: A, x: 0, y: 1.5, theta_deg: 0}"));
  EXPECT_THAT(e.what(), HasSubstr("both sides are in sector A"));
}

TEST(PlannerMap, DefaultPlaceMustBeInItsSector) {
  const MapError e =
      expect_error(replace(kTwoRooms, "    kind: room\n", "    kind: room\n    default_place: p\n"));
  EXPECT_EQ(e.field(), "sectors[0].default_place");
  EXPECT_THAT(e.what(), HasSubstr("place 'p' is not in sector A"));
}

TEST(PlannerMap, SyntaxErrorAndMissingFile) {
  const MapError syntax = expect_error("sectors: [ {id: A\n");
  EXPECT_GT(syntax.line(), 0);
  EXPECT_THAT(syntax.what(), HasSubstr("YAML syntax error"));
  EXPECT_THROW(load_map("/nonexistent/map.yaml"), MapError);
  try {
    load_map("/nonexistent/map.yaml");
  } catch (const MapError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/map.yaml: cannot open"));
  }
}

TEST(PlannerMap, ShippedOfficeMapMatchesTheFloorPlan) {
  const TopologicalMap m = load_map(kOfficeMap);
  EXPECT_EQ(m.sectors().size(), 7u);
  EXPECT_EQ(m.gateways().size(), 9u);
  EXPECT_EQ(m.places().size(), 5u);
  // The frames are informative only, but here they let us check that both
  // sides of every gateway are the same global point with opposite headings
  // (docs/office.md gives the global centres).
  const std::map<std::string, Vec2> centres{{"D1", {6, 10}}, {"D2", {17, 9}}, {"D3", {8, 3}},
                                            {"D4", {12, 9}}, {"D5", {16, 7}}, {"D6", {20, 3}},
                                            {"D7", {20, 8}}, {"O1", {7, 6}},  {"O2", {7, 8.5}}};
  for (const Gateway& g : m.gateways()) {
    SCOPED_TRACE(g.id);
    const Pose2 a = compose(m.sectors()[g.sides[0].sector].frame, g.sides[0].pose);
    const Pose2 b = compose(m.sectors()[g.sides[1].sector].frame, g.sides[1].pose);
    EXPECT_NEAR(a.x, centres.at(g.id).x, 1e-9);
    EXPECT_NEAR(a.y, centres.at(g.id).y, 1e-9);
    EXPECT_NEAR(b.x, a.x, 1e-9);
    EXPECT_NEAR(b.y, a.y, 1e-9);
    EXPECT_NEAR(std::abs(geometry::wrap_angle(a.theta - b.theta)), std::numbers::pi, 1e-9);
    if (g.sides.size() == 3) {  // D1's far face: J1 and C2, the same place and heading
      const Pose2 c = compose(m.sectors()[g.sides[2].sector].frame, g.sides[2].pose);
      EXPECT_NEAR(c.x, b.x, 1e-9);
      EXPECT_NEAR(c.y, b.y, 1e-9);
      EXPECT_NEAR(geometry::wrap_angle(c.theta - b.theta), 0.0, 1e-9);
    }
    EXPECT_NEAR(g.width_m, g.id == "O2" ? std::sqrt(13.0) : g.kind == GatewayKind::kDoor ? 1.4 : 2.0, 1e-3);
  }
  const Gateway& d1 = m.gateways()[*m.find_gateway("D1")];
  ASSERT_EQ(d1.sides.size(), 3u);
  EXPECT_EQ(m.sectors()[d1.sides[1].sector].id, "J1");
  EXPECT_EQ(m.sectors()[d1.sides[2].sector].id, "C2");
  EXPECT_TRUE(d1.crosses(0, 1));
  EXPECT_TRUE(d1.crosses(2, 0));
  EXPECT_FALSE(d1.crosses(1, 2));
  // Frame changes through D1: R1 -> C2 turns by a half turn, J1 -> C2 by none.
  // A point 0.6 m south of D1, global (6, 9.4): R1 (6, -0.6), J1 (2, 3.4), C2 (-2, 2.4).
  const Pose2 in_c2 = m.across(*m.find_gateway("D1"), 0, 2, Pose2{6.0, -0.6, 0.0});
  EXPECT_NEAR(in_c2.x, -2.0, 1e-9);
  EXPECT_NEAR(in_c2.y, 2.4, 1e-9);
  const Pose2 from_j1 = m.across(*m.find_gateway("D1"), 1, 2, Pose2{2.0, 3.4, 0.3});
  EXPECT_NEAR(from_j1.x, -2.0, 1e-9);
  EXPECT_NEAR(from_j1.y, 2.4, 1e-9);
  EXPECT_NEAR(from_j1.theta, 0.3, 1e-9);
  const Pose2 back = m.across(*m.find_gateway("D1"), 2, Pose2{-2.0, 2.4, 0.0});  // a far side: to the near one
  EXPECT_NEAR(back.x, 6.0, 1e-9);
  EXPECT_NEAR(back.y, -0.6, 1e-9);
  EXPECT_THROW((void)m.across(*m.find_gateway("D1"), 0, Pose2{}), std::logic_error);
  const Sector& c1 = m.sectors()[*m.find_sector("C1")];
  EXPECT_EQ(c1.kind, SectorKind::kCorridor);
  EXPECT_NEAR(c1.frame.theta, std::numbers::pi / 2, 1e-12);
  const Place& desk = m.places()[*m.find_place("desk")];
  const Pose2 desk_global = compose(m.sectors()[desk.sector].frame, desk.pose);
  EXPECT_NEAR(desk_global.x, 12.0, 1e-9);
  EXPECT_NEAR(desk_global.y, 12.9, 1e-9);
  const Place& start = m.places()[*m.find_place("start_c1")];
  const Pose2 start_global = compose(m.sectors()[start.sector].frame, start.pose);
  EXPECT_NEAR(start_global.x, 7.0, 1e-9);
  EXPECT_NEAR(start_global.y, 1.0, 1e-9);
  EXPECT_NEAR(start_global.theta, std::numbers::pi / 2, 1e-9);  // facing north
}

TEST(PlannerMap, FrameChangeAcrossTheRotatedCorridorsDoor) {
  const TopologicalMap m = load_map(kOfficeMap);
  const std::size_t d3 = *m.find_gateway("D3");
  const int c1_side = *m.gateways()[d3].side_in(*m.find_sector("C1"));
  // 0.5 m inside C1 from D3, facing the door: global (7.5, 3), facing east.
  const Pose2 in_c1{3.0, 0.5, -std::numbers::pi / 2};
  const Pose2 in_r3 = m.across(d3, c1_side, in_c1);
  EXPECT_NEAR(in_r3.x, -0.5, 1e-9);  // R3's frame: origin (8, 0), not turned
  EXPECT_NEAR(in_r3.y, 3.0, 1e-9);
  EXPECT_NEAR(in_r3.theta, 0.0, 1e-9);
  const Pose2 back = m.across(d3, 1 - c1_side, in_r3);
  EXPECT_NEAR(back.x, in_c1.x, 1e-9);
  EXPECT_NEAR(back.y, in_c1.y, 1e-9);
  EXPECT_NEAR(back.theta, in_c1.theta, 1e-9);
}

}  // namespace
}  // namespace fzm::planner
