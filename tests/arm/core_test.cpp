// The arm controller's core without DDS: superposition, propagation, the
// "no obstacle" encoding, arrival and stuck detection, parameters. Expected
// values are worked out by hand from the small units in test_models.hpp.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fzm/arm/params.hpp"
#include "fzm/arm/session.hpp"
#include "test_models.hpp"

namespace fzm::arm {
namespace {

using namespace fzm::arm::testing;

std::array<double, 1> tau1(ArmController& c, double dtheta, LinkSense s, UnitTrace* trace = nullptr) {
  std::array<double, 1> dt{dtheta}, tau{};
  std::array<LinkSense, 1> senses{s};
  std::array<UnitTrace, 1> tr{};
  c.step(dt, senses, tau, tr);
  if (trace) *trace = tr[0];
  return tau;
}

// Target far on the left (Δθ = -2: "left" 1), nothing seen: the left pass is
// fed far left (-0.5), the right pass far right (+0.5); both give L = 0.3,
// superposed 0.6.
TEST(ArmCore, FreeSpaceAttractionFromBothPasses) {
  ArmController c = one_link();
  UnitTrace t;
  const auto tau = tau1(c, -2.0, nothing(), &t);
  EXPECT_DOUBLE_EQ(t.left, 0.3);
  EXPECT_DOUBLE_EQ(t.right, 0.3);
  EXPECT_DOUBLE_EQ(tau[0], 0.6);
  // Target on the right: R + R.
  EXPECT_DOUBLE_EQ(tau1(c, 2.0, nothing())[0], -0.6);
}

// Δθ = -0.5: left 0.5, contact 0.5. Each pass: (0.5 * 0.3 + 0.5 * 0) / 1 = 0.15.
TEST(ArmCore, NearTargetTheContactRowSlowsDown) {
  ArmController c = one_link();
  EXPECT_DOUBLE_EQ(tau1(c, -0.5, nothing())[0], 0.3);
  EXPECT_DOUBLE_EQ(tau1(c, 0.0, nothing())[0], 0.0);
}

// Left obstacle at -0.15: far_left 0.5, close_left 0.5; left pass
// (0.5 * 0.3 + 0.5 * -1) / 1 = -0.35; right pass far right 0.3; sum -0.05.
TEST(ArmCore, RepulsionFromTheLeftPass) {
  ArmController c = one_link();
  UnitTrace t;
  const auto tau = tau1(c, -2.0, left_at(-0.15), &t);
  EXPECT_DOUBLE_EQ(t.left, -0.35);
  EXPECT_DOUBLE_EQ(t.right, 0.3);
  EXPECT_NEAR(tau[0], -0.05, 1e-15);
}

// Close on both sides: the left pass says RB (-1), the right pass LB (+1);
// superposed, the link holds instead of being pushed into the right obstacle
// (which the left obstacle alone would do: RB + R from far right = -1).
TEST(ArmCore, RepulsionFromOneSideDoesNotPushIntoTheOther) {
  ArmController c = one_link();
  EXPECT_DOUBLE_EQ(tau1(c, -2.0, both(-0.05, 0.05))[0], 0.0);
  EXPECT_DOUBLE_EQ(tau1(c, -2.0, left_at(-0.05))[0], -0.7);
  // Right obstacle nearer than the left one (0.05 vs -0.15): net motion is
  // away from the right one, i.e. to the left.
  EXPECT_GT(tau1(c, 2.0, both(-0.15, 0.05))[0], 0.0);
}

// Closed loop on a 1-D "link" between two walls with the target beyond the
// left wall: the superposed command never lets it touch either wall.
TEST(ArmCore, ClosedLoopBetweenTwoWallsStaysClear) {
  for (const double wall_gap : {0.12, 0.2, 0.3}) {
    for (const double dtheta : {-2.0, 2.0}) {
      ArmController c = one_link();
      double p = 0.0;  // lateral position, + to the left
      const double left_wall = wall_gap / 2.0, right_wall = -wall_gap / 2.0;
      double closest = 1.0;
      for (int k = 0; k < 2000; ++k) {
        const double dl = -(left_wall - p), dr = p - right_wall;
        LinkSense s{dl > -0.5, dl, dr < 0.5, dr};
        ASSERT_GT(dl, -0.5);
        closest = std::min({closest, -dl, dr});
        ASSERT_GT(-dl, 0.0) << "gap " << wall_gap << " step " << k;
        ASSERT_GT(dr, 0.0) << "gap " << wall_gap << " step " << k;
        p += tau1(c, dtheta, s)[0] * 0.005;  // a small step per iteration
      }
      EXPECT_GT(closest, 0.0);
    }
  }
}

// Propagation: link 2 sees an obstacle close on its left (-0.05), link 1
// nothing, target of link 1 on the left. Link 1's left pass gets d1 = far
// left, d2 = -0.05 -> RB (-1); its right pass (far right, far right) -> L
// 0.3: link 1 reverses (-0.7). Without propagation d2 is fed far left: L + L.
TEST(ArmCore, DistalDistancesInformProximalUnits) {
  const std::array<double, 2> dtheta{-2.0, 0.0};
  const std::array<LinkSense, 2> senses{nothing(), left_at(-0.05)};
  std::array<double, 2> tau{};
  ArmController on = two_links({.propagation = true});
  on.step(dtheta, senses, tau);
  EXPECT_DOUBLE_EQ(tau[0], -0.7);
  EXPECT_DOUBLE_EQ(tau[1], 0.0);  // link 2 at its target: the contact row, nil
  ArmController off = two_links({.propagation = false});
  off.step(dtheta, senses, tau);
  EXPECT_DOUBLE_EQ(tau[0], 0.6);
  EXPECT_EQ(off.encoded_distance(0, 1, Side::kLeft, senses[1]), -0.5);
  EXPECT_EQ(on.encoded_distance(0, 1, Side::kLeft, senses[1]), -0.05);
}

// With a propagation range, a distal distance is passed on only within it.
TEST(ArmCore, PropagationRangeLimitsWhatDistalLinksPassOn) {
  const std::array<double, 2> dtheta{-2.0, 0.0};
  std::array<double, 2> tau{};
  ArmController c = two_links({.propagation = true, .propagation_range_m = 0.04});
  c.step(dtheta, std::array<LinkSense, 2>{nothing(), left_at(-0.05)}, tau);
  EXPECT_DOUBLE_EQ(tau[0], 0.6);  // 0.05 > 0.04: link 1 is told "far"
  c.step(dtheta, std::array<LinkSense, 2>{nothing(), left_at(-0.03)}, tau);
  EXPECT_DOUBLE_EQ(tau[0], -0.7);  // within range: RB + L
  // The link's own distance is never limited.
  EXPECT_EQ(c.encoded_distance(1, 1, Side::kLeft, left_at(-0.05)), -0.05);
  EXPECT_THROW(two_links({.propagation = true, .propagation_range_m = -1.0}), std::invalid_argument);
}

TEST(ArmCore, NoObstacleIsFedAsTheFarEndOfTheUniverse) {
  ArmController c = one_link();
  EXPECT_EQ(c.encoded_distance(0, 0, Side::kLeft, nothing()), -0.5);
  EXPECT_EQ(c.encoded_distance(0, 0, Side::kRight, nothing()), 0.5);
  // A detected value is fed as measured, with its sign forced to its side.
  EXPECT_EQ(c.encoded_distance(0, 0, Side::kLeft, left_at(-0.12)), -0.12);
  EXPECT_EQ(c.encoded_distance(0, 0, Side::kRight, LinkSense{false, 0, true, -0.001}), 0.0);
}

TEST(ArmCore, OutputGainAndClamp) {
  ArmController c = one_link({.propagation = true, .output_gain = 2.0});
  EXPECT_DOUBLE_EQ(tau1(c, -2.0, nothing())[0], 1.0);  // 2 * 0.6 clamped
  EXPECT_DOUBLE_EQ(tau1(c, -0.5, nothing())[0], 0.6);  // 2 * 0.3
}

TEST(ArmCore, UnitShapeIsChecked) {
  // The distal model given as link 1 of 2 lacks the d2 input.
  EXPECT_THROW(LinkUnit(fuzzy::Controller(distal_unit()), 0, 2, "x"), std::invalid_argument);
  fuzzy::Model unsigned_d = distal_unit();
  unsigned_d.inputs[1].min = 0.0;
  // Refused before it reaches LinkUnit now: its left sets lie outside [0, 0.5].
  EXPECT_THROW(LinkUnit(fuzzy::Controller(unsigned_d), 0, 1, "x"), fuzzy::ModelError);
  std::vector<LinkUnit> swapped;
  swapped.emplace_back(fuzzy::Controller(distal_unit()), 0, 1, "a");
  swapped.emplace_back(fuzzy::Controller(distal_unit()), 0, 1, "b");
  EXPECT_THROW(ArmController(std::move(swapped), {}), std::invalid_argument);
}

// ---- motion monitor --------------------------------------------------------

TEST(ArmMonitor, ArrivesWithinTolerance) {
  MotionMonitor m(1.0, 0.01);
  EXPECT_EQ(m.update(0.0, 0.5, 0.05), MotionState::kMoving);
  EXPECT_EQ(m.update(0.1, 0.05, 0.05), MotionState::kArrived);
  EXPECT_EQ(m.update(0.2, 0.2, 0.05), MotionState::kMoving);  // pushed off again
}

TEST(ArmMonitor, StuckAfterNoProgressForTheConfiguredTime) {
  MotionMonitor m(1.0, 0.01);
  EXPECT_EQ(m.update(0.0, 0.5, 0.05), MotionState::kMoving);
  EXPECT_EQ(m.update(0.5, 0.495, 0.05), MotionState::kMoving);  // less than 0.01: no progress
  EXPECT_EQ(m.update(0.99, 0.6, 0.05), MotionState::kMoving);
  EXPECT_EQ(m.update(1.0, 0.6, 0.05), MotionState::kStuck);
  EXPECT_EQ(m.update(1.5, 0.48, 0.05), MotionState::kMoving);  // progress again
  EXPECT_EQ(m.update(2.4, 0.48, 0.05), MotionState::kMoving);
  EXPECT_EQ(m.update(2.5, 0.48, 0.05), MotionState::kStuck);
  m.reset();
  EXPECT_EQ(m.update(3.0, 0.48, 0.05), MotionState::kMoving);
}

// ---- session ---------------------------------------------------------------

ArmParams params() {
  ArmParams p;
  p.controllers = {"unused"};
  p.stuck_time_s = 1.0;
  return p;
}

TEST(ArmSessionTest, IdleWithoutTargetThenMovesAndArrives) {
  ArmSession s(params(), one_link());
  const std::array<double, 1> q{0.0};
  const std::array<LinkSense, 1> senses{nothing()};
  StepOutput out = s.step({.step = 3, .stamp_ns = 0, .joints_rad = q, .links = senses});
  EXPECT_EQ(out.state, MotionState::kIdle);
  EXPECT_EQ(out.step, 3u);
  EXPECT_EQ(out.tau, std::vector<double>{0.0});

  ASSERT_FALSE(s.set_target({.id = 7, .joints_rad = {2.0}, .tolerance_rad = 0.1}));
  out = s.step({.step = 4, .stamp_ns = 50'000'000, .joints_rad = q, .links = senses});
  EXPECT_EQ(out.state, MotionState::kMoving);
  EXPECT_EQ(out.target_id, 7u);
  EXPECT_DOUBLE_EQ(out.distance_rad, 2.0);
  EXPECT_DOUBLE_EQ(out.tau[0], 0.6);  // Δθ = -2: target on the left, turn CCW

  const std::array<double, 1> near{1.95};
  out = s.step({.step = 5, .stamp_ns = 100'000'000, .joints_rad = near, .links = senses});
  EXPECT_EQ(out.state, MotionState::kArrived);
  EXPECT_NEAR(out.distance_rad, 0.05, 1e-12);
}

TEST(ArmSessionTest, DefaultToleranceFromParameters) {
  ArmSession s(params(), one_link());
  ASSERT_FALSE(s.set_target({.id = 1, .joints_rad = {0.03}, .tolerance_rad = 0.0}));
  const std::array<double, 1> q{0.0};
  const std::array<LinkSense, 1> senses{nothing()};
  EXPECT_EQ(s.step({.joints_rad = q, .links = senses}).state, MotionState::kArrived);  // 0.03 <= 0.035
}

TEST(ArmSessionTest, TheDescribedJointLimitsRefuseATargetTheArmCannotReach) {
  ArmSession s(params(), one_link());
  ASSERT_FALSE(s.set_target({.id = 1, .joints_rad = {2.5}}));  // not described yet: any finite joint
  ASSERT_FALSE(s.set_joint_limits({-2.0}, {2.0}));
  const auto refused = s.set_target({.id = 2, .joints_rad = {2.5}});
  ASSERT_TRUE(refused.has_value());
  EXPECT_NE(refused->find("outside the arm's limits"), std::string::npos) << *refused;
  EXPECT_FALSE(s.set_target({.id = 3, .joints_rad = {2.0}}));  // the bound itself is reachable
  EXPECT_FALSE(s.set_target({.id = 4, .joints_rad = {-2.0}}));
}

TEST(ArmSessionTest, ADescriptionThatDoesNotFitTheControllersIsRefused) {
  ArmSession s(params(), one_link());
  EXPECT_TRUE(s.set_joint_limits({-1.0, -1.0}, {1.0, 1.0}).has_value());  // two joints, one controller
  EXPECT_TRUE(s.set_joint_limits({1.0}, {-1.0}).has_value());             // min > max
  EXPECT_TRUE(s.set_joint_limits({std::nan("")}, {1.0}).has_value());
  EXPECT_FALSE(s.set_target({.id = 1, .joints_rad = {3.0}}));  // so no limits were kept
}

TEST(ArmSessionTest, BadInputsStopTheArmAndSayWhy) {
  ArmSession s(params(), one_link());
  EXPECT_TRUE(s.set_target({.id = 1, .joints_rad = {0.0, 1.0}}).has_value());
  EXPECT_TRUE(s.set_target({.id = 1, .joints_rad = {std::nan("")}}).has_value());
  ASSERT_FALSE(s.set_target({.id = 1, .joints_rad = {1.0}}));
  const std::array<double, 2> q2{0.0, 0.0};
  const std::array<LinkSense, 1> senses{nothing()};
  StepOutput out = s.step({.joints_rad = q2, .links = senses});
  EXPECT_EQ(out.state, MotionState::kStopped);
  EXPECT_FALSE(out.error.empty());
  EXPECT_EQ(out.tau, std::vector<double>{0.0});
  const std::array<double, 1> qnan{std::nan("")};
  out = s.step({.joints_rad = qnan, .links = senses});
  EXPECT_EQ(out.state, MotionState::kStopped);
  EXPECT_EQ(s.stopped(9).tau, std::vector<double>{0.0});
  EXPECT_EQ(s.stopped(9).step, 9u);
}

TEST(ArmSessionTest, StuckWhenHeldAgainstAnObstacle) {
  ArmSession s(params(), one_link());
  ASSERT_FALSE(s.set_target({.id = 1, .joints_rad = {2.0}, .tolerance_rad = 0.05}));
  const std::array<double, 1> q{0.0};
  const std::array<LinkSense, 1> senses{left_at(-0.15)};
  MotionState last = MotionState::kIdle;
  for (int k = 0; k <= 20; ++k) {
    last = s.step({.step = static_cast<std::uint64_t>(k),
                   .stamp_ns = k * 50'000'000LL,
                   .joints_rad = q,
                   .links = senses})
               .state;
    if (k < 20) {
      EXPECT_EQ(last, MotionState::kMoving) << k;
    }
  }
  EXPECT_EQ(last, MotionState::kStuck);  // 1 s without progress
}

// ---- parameters ------------------------------------------------------------

class ArmParamsFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(FZM_BINARY_DIR) / "tests-arm-params" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::create_directories(dir_ / "units");
    std::ofstream(dir_ / "units" / "l1.yaml") << "x";
  }
  std::filesystem::path write(const std::string& text) {
    const auto p = dir_ / "arm.yaml";
    std::ofstream(p) << text;
    return p;
  }
  std::filesystem::path dir_;
};

TEST_F(ArmParamsFile, ReadsEveryFieldAndResolvesPathsAgainstTheFile) {
  const ArmParams p = load_params(
      write("controllers: [units/l1.yaml]\npropagation: false\npropagation_range_m: 0.05\n"
            "arrival_tolerance_rad: 0.02\nstuck_time_s: 3\n"
            "stuck_progress_rad: 0.005\ninput_deadline_s: 0.5\ncommand_validity_s: 0.1\noutput_gain: 0.8\n"));
  ASSERT_EQ(p.controllers.size(), 1u);
  EXPECT_EQ(p.controllers[0], (dir_ / "units" / "l1.yaml").lexically_normal());
  EXPECT_FALSE(p.propagation);
  EXPECT_DOUBLE_EQ(p.propagation_range_m, 0.05);
  EXPECT_DOUBLE_EQ(p.arrival_tolerance_rad, 0.02);
  EXPECT_DOUBLE_EQ(p.stuck_time_s, 3.0);
  EXPECT_DOUBLE_EQ(p.stuck_progress_rad, 0.005);
  EXPECT_DOUBLE_EQ(p.input_deadline_s, 0.5);
  EXPECT_DOUBLE_EQ(p.command_validity_s, 0.1);
  EXPECT_DOUBLE_EQ(p.output_gain, 0.8);
}

void expect_error(const std::filesystem::path& file, const std::string& fragment) {
  try {
    load_params(file);
    ADD_FAILURE() << "no error for " << fragment;
  } catch (const ParamError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

// The unified wording (config::ConfigError, "file:line: field: problem"):
// before common/config the arm wrote "file:line:column: ..." and its own
// phrases ("unknown parameter 'x'", "must be a positive number").
TEST_F(ArmParamsFile, ErrorsNameTheFileLineAndField) {
  expect_error(write("controllers: [units/l1.yaml]\nstuck_time: 3\n"), ":2: stuck_time: unknown key");
  expect_error(write("controllers: [units/l1.yaml]\nstuck_time_s: soon\n"),
               ":2: stuck_time_s: expected a number, got 'soon'");
  expect_error(write("controllers: [units/l1.yaml]\nstuck_time_s: -1\n"),
               ":2: stuck_time_s: must be in (0, 86400]");
  expect_error(write("controllers: [units/missing.yaml]\n"), ":1: controllers[0]: no such file");
  expect_error(write("propagation: yes\n"), ":1: propagation: expected true or false");
  expect_error(write("propagation: true\n"), "controllers: at least one");
  expect_error(write("controllers: [a\n"), "arm.yaml:");
  expect_error(dir_ / "absent.yaml", "absent.yaml: cannot open the file");
}

// Issue 15: 68 of the arm's mutants gave value errors without a line,
// though docs/arm.md promises file, line and field; non-finite and absurd
// values are refused where they stand.
TEST_F(ArmParamsFile, ValueErrorsCarryTheirLine) {
  const std::string head = "controllers: [units/l1.yaml]\n";
  expect_error(write(head + "stuck_time_s: .nan\n"), ":2: stuck_time_s: expected a finite number");
  expect_error(write(head + "input_deadline_s: .inf\n"), ":2: input_deadline_s: expected a finite number");
  expect_error(write(head + "command_validity_s: 1e300\n"), ":2: command_validity_s: must be in (0, 86400]");
  expect_error(write(head + "propagation_range_m: 6e6\n"), ":2: propagation_range_m: must be in [0, 10000]");
  expect_error(write(head + "arrival_tolerance_rad: 9.2e18\n"),
               ":2: arrival_tolerance_rad: must be in (0, 6.3]");
  expect_error(write(head + "output_gain: 1e9\n"), ":2: output_gain: must be in (0, 100]");
  for (const char* bad : {"stuck_time_s: -.nan\n", "output_gain: .NaN\n", "stuck_progress_rad: 0\n"}) {
    try {
      load_params(write(head + bad));
      ADD_FAILURE() << "accepted " << bad;
    } catch (const ParamError& e) {
      EXPECT_EQ(e.line(), 2) << e.what();
      EXPECT_FALSE(e.field().empty()) << e.what();
    }
  }
}

// Found by tests/fuzz/fuzz_arm_params: a controller file name with a
// component longer than the file system takes (ENAMETOOLONG) made
// std::filesystem::exists throw out of the loader, a crash instead of a
// ParamError at the line.
TEST_F(ArmParamsFile, AFileNameTooLongIsAnErrorAtItsLine) {
  const std::string name(300, 'a');
  expect_error(write("controllers:\n  - units/l1.yaml\n  - units/" + name + ".yaml\n"),
               ":3: controllers[1]: cannot look for");
}

// docs/arm.md's parameter table is the declaration's (core/src/params.cpp).
TEST(ArmParamsDocs, DocsTableIsTheDeclaration) {
  std::ifstream in(FZM_SOURCE_DIR "/docs/arm.md");
  ASSERT_TRUE(in);
  std::stringstream doc;
  doc << in.rdbuf();
  const auto block = config::generated_block(doc.str(), "arm parameters");
  ASSERT_TRUE(block.has_value()) << "docs/arm.md: no <!-- generated: arm parameters --> block";
  EXPECT_EQ(*block, config::markdown_table(param_list()))
      << "docs/arm.md's parameter table is stale: paste `fzm-arm --list-params --markdown` between the "
         "markers";
}

}  // namespace
}  // namespace fzm::arm

// ---- the shipped controllers (config/arm.yaml) ----------------------------
namespace fzm::arm {
namespace {

ArmController shipped(bool propagation) {
  ArmParams p = load_params(std::filesystem::path(FZM_SOURCE_DIR) / "config" / "arm.yaml");
  // Unlimited range: these cases check the units themselves.
  return ArmController(load_units(p.controllers), {.propagation = propagation, .output_gain = p.output_gain});
}

std::array<double, 3> step3(ArmController& c, std::array<double, 3> dtheta, std::array<LinkSense, 3> s) {
  std::array<double, 3> tau{};
  c.step(dtheta, s, tau);
  return tau;
}

// Table 1, row "far left" (Δθ <= -0.6), nothing seen: far left -> Ls and far
// right -> Ls (0.3 each, the triangles' peaks); row "far right": Rs + Rs.
TEST(ArmShipped, FreeSpaceIsTableOneTwice) {
  ArmController c = shipped(true);
  const LinkSense none{};
  const auto tau = step3(c, {-1.0, -1.0, 1.0}, {none, none, none});
  EXPECT_NEAR(tau[0], 0.6, 1e-12);
  EXPECT_NEAR(tau[1], 0.6, 1e-12);
  EXPECT_NEAR(tau[2], -0.6, 1e-12);
  // The "contact" row: at the target, nil.
  EXPECT_NEAR(step3(c, {0.0, 0.0, 0.0}, {none, none, none})[1], 0.0, 1e-12);
}

// Link 2 close on its left (-0.05: close_left 1): Rbb (-1) from the left
// pass, Ls (0.3) from the right pass.
TEST(ArmShipped, CloseLeftRepelsToTheRight) {
  ArmController c = shipped(true);
  const LinkSense none{};
  const auto tau = step3(c, {0.0, -1.0, 0.0}, {none, LinkSense{true, -0.05, false, 0.0}, none});
  EXPECT_NEAR(tau[1], -0.7, 1e-12);
}

// Link 3 close on its left (-0.04: close_left of link 3's sets 1), link 1
// far from everything, target of link 1 far left. Left pass of unit 1: the
// Table 1 rule (far left, far left) Ls 0.3 and the distal rule Rb -0.6, each
// weight 1: -0.15; right pass Ls 0.3: total 0.15 (slowed from 0.6). Off:
// Table 1 alone, 0.6.
TEST(ArmShipped, DistalObstacleSlowsTheProximalLink) {
  const LinkSense none{};
  const std::array<LinkSense, 3> s{none, none, LinkSense{true, -0.04, false, 0.0}};
  ArmController on = shipped(true);
  EXPECT_NEAR(step3(on, {-1.0, 0.0, 0.0}, s)[0], 0.15, 1e-12);
  ArmController off = shipped(false);
  EXPECT_NEAR(step3(off, {-1.0, 0.0, 0.0}, s)[0], 0.6, 1e-12);
}

// ---- the conjunctive distal rules (chapter §3.2's rule form) --------------

ArmController shipped_form(DistalRules form, double range_m = 0.0) {
  ArmParams p = load_params(std::filesystem::path(FZM_SOURCE_DIR) / "config" / "arm.yaml");
  return ArmController(load_units(p.controllers), {.propagation = true,
                                                   .propagation_range_m = range_m,
                                                   .output_gain = p.output_gain,
                                                   .distal_rules = form});
}

// Link 1 of 3 (two distal links), target far left (Δθ1 = -1: far_left 1).
// Left pass: d1 = -0.21 in link 1's sets: left 0.5 (trapezoid -0.49 -0.35
// -0.28 -0.14, (−0.14+0.21)/0.14), close_left 0.5; d2 = -0.12 in link 2's
// sets: left 0.2 ((−0.1+0.12)/0.1), close_left 0.8 ((−0.12+0.2)/0.1); link 3
// sees nothing: far left (-0.4), far_left 1. The conjunctive rules that
// fire, product AND (d1, d2, d3, Δθ1), and their consequents:
//   left       left       far_left far_left  0.5·0.2·1·1 = 0.1  own term wins (tie): T1[far_left][left] Rs
//   -0.3 left       close_left far_left far_left  0.5·0.8     = 0.4  d2's close_left wins:
//        merged: (Rs -0.3 + the file's "d2 close_left -> Rb" -0.6) / 2 = -0.45, a tie
//                between Rs and Rb, broken towards Rb: -0.6
//        as own: T1[far_left][close_left] Rbb -1.0
//   close_left left       far_left far_left  0.5·0.2     = 0.1  own close_left: Rbb -1.0
//   close_left close_left far_left far_left  0.5·0.8     = 0.4  tie, own first: Rbb -1.0
// Eq. (5), the firings sum to 1: merged 0.1·-0.3 + 0.4·-0.6 + 0.5·-1 = -0.77,
// as own 0.1·-0.3 + 0.9·-1 = -0.93. Right pass: nothing on any right side,
// all far_right: T1[far_left][far_right] = Ls 0.3. τ1 = -0.47 and -0.63.
// The one-input form, no gate: Table 1 left 0.5 -> Rs, close_left 0.5 -> Rbb,
// and "d2 close_left -> Rb" 0.8: (-0.15 - 0.5 - 0.48) / 1.8 = -0.62777...
// With a 0.06 m gate d2 is "far" (-0.5) in every form: -0.65 + 0.3.
TEST(ArmConjunctive, TwoDistalLinksHandComputed) {
  const LinkSense none{};
  const std::array<LinkSense, 3> s{LinkSense{true, -0.21, false, 0.0}, LinkSense{true, -0.12, false, 0.0},
                                   none};
  const std::array<double, 3> dtheta{-1.0, 0.0, 0.0};
  std::array<double, 3> tau{};
  std::array<UnitTrace, 3> trace{};
  ArmController merged = shipped_form(DistalRules::kConjunctive);
  merged.step(dtheta, s, tau, trace);
  EXPECT_NEAR(trace[0].left, -0.77, 1e-12);
  EXPECT_NEAR(trace[0].right, 0.3, 1e-12);
  EXPECT_NEAR(tau[0], -0.47, 1e-12);
  // The same LinkUnit evaluated alone, inputs as above.
  LinkUnit unit = merged.unit(0);
  EXPECT_NEAR(unit.evaluate(-1.0, std::array<double, 3>{-0.21, -0.12, -0.4}), -0.77, 1e-12);

  ArmController as_own = shipped_form(DistalRules::kConjunctiveAsOwn);
  as_own.step(dtheta, s, tau, trace);
  EXPECT_NEAR(trace[0].left, -0.93, 1e-12);
  EXPECT_NEAR(tau[0], -0.63, 1e-12);

  ArmController one = shipped_form(DistalRules::kOneInput);
  one.step(dtheta, s, tau, trace);
  EXPECT_NEAR(trace[0].left, -1.13 / 1.8, 1e-12);
  EXPECT_NEAR(tau[0], -1.13 / 1.8 + 0.3, 1e-12);
  for (const DistalRules form :
       {DistalRules::kOneInput, DistalRules::kConjunctive, DistalRules::kConjunctiveAsOwn}) {
    ArmController gated = shipped_form(form, 0.06);
    gated.step(dtheta, s, tau, trace);
    EXPECT_NEAR(tau[0], -0.35, 1e-12) << to_string(form);
  }
}

// At its target (Δθ1 = 0: contact 1) with link 2 close on its left (-0.05,
// close_left 1): the one-input rule "d2 close_left -> Rb" (-0.6, weight 1)
// averages with Table 1's contact cell nil (weight 1) in the left pass:
// -0.3; the right pass is nil: τ1 = -0.3, link 1 leaves its target. Merged:
// one rule fires, nearest term to (nil + Rb) / 2 = -0.3: Rs, the same -0.3.
// As own: the contact row's close_left cell, nil: τ1 = 0.
TEST(ArmConjunctive, AtTheTargetWithADistalLinkClose) {
  const LinkSense none{};
  const std::array<LinkSense, 3> s{none, LinkSense{true, -0.05, false, 0.0}, none};
  const std::array<double, 3> dtheta{0.0, 0.0, 0.0};
  std::array<double, 3> tau{};
  ArmController one = shipped_form(DistalRules::kOneInput);
  one.step(dtheta, s, tau);
  EXPECT_NEAR(tau[0], -0.3, 1e-12);
  ArmController merged = shipped_form(DistalRules::kConjunctive);
  merged.step(dtheta, s, tau);
  EXPECT_NEAR(tau[0], -0.3, 1e-12);
  ArmController as_own = shipped_form(DistalRules::kConjunctiveAsOwn);
  as_own.step(dtheta, s, tau);
  EXPECT_NEAR(tau[0], 0.0, 1e-12);
}

// Every distal link clear (nothing detected: far): the conjunctive unit is
// Table 1 exactly, as the one-input unit is then.
TEST(ArmConjunctive, WithTheDistalLinksClearItIsTableOne) {
  for (const DistalRules form : {DistalRules::kConjunctive, DistalRules::kConjunctiveAsOwn}) {
    ArmController conj = shipped_form(form);
    ArmController one = shipped_form(DistalRules::kOneInput);
    const LinkSense none{};
    for (const double dt : {-1.0, -0.4, -0.1, 0.0, 0.05, 0.2, 0.45, 1.0}) {
      for (const double d1 : {-0.6, -0.3, -0.2, -0.1, -0.01}) {
        const std::array<LinkSense, 3> s{LinkSense{true, d1, true, -d1}, none, none};
        std::array<double, 3> a{}, b{};
        conj.step(std::array<double, 3>{dt, dt, dt}, s, a);
        one.step(std::array<double, 3>{dt, dt, dt}, s, b);
        for (std::size_t j = 0; j < 3; ++j)
          EXPECT_NEAR(a[j], b[j], 1e-12) << dt << " " << d1 << " link " << j;
      }
    }
  }
}

// One rule per (d_j, ..., d_n, Δθ_j) tuple: 6·6·6·5 for link 1, 6·6·5 for
// link 2; link 3 (no distal link) keeps its 30 Table 1 cells.
TEST(ArmConjunctive, RuleCountsAndShape) {
  ArmController conj = shipped_form(DistalRules::kConjunctive);
  EXPECT_EQ(conj.unit(0).controller().model().rules.size(), 1080u);
  EXPECT_EQ(conj.unit(1).controller().model().rules.size(), 180u);
  EXPECT_EQ(conj.unit(2).controller().model().rules.size(), 30u);
  for (const auto& r : conj.unit(0).controller().model().rules) EXPECT_EQ(r.antecedents.size(), 4u);
  EXPECT_EQ(conj.unit(0).controller().model().conjunction, fuzzy::Norm::Product);
  // A table with a hole is refused, naming the source.
  fuzzy::Model m = conj.unit(2).controller().model();  // link 3's Table 1 ...
  m.inputs.push_back(m.inputs[fuzzy::find_input(m, "distance")]);
  m.inputs.back().name = "distal_distance_2";  // ... as the proximal unit of a 2-link arm
  m.rules.pop_back();
  try {
    conjunctive_model(m, 0, 2, "holey.yaml");
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(
        std::string(e.what()).find("holey.yaml: conjunctive distal rules: the full delta_theta x distance"),
        std::string::npos)
        << e.what();
  }
}

TEST_F(ArmParamsFile, DistalRulesKey) {
  EXPECT_EQ(load_params(write("controllers: [units/l1.yaml]\n")).distal_rules, DistalRules::kOneInput);
  EXPECT_EQ(load_params(write("controllers: [units/l1.yaml]\ndistal_rules: conjunctive\n")).distal_rules,
            DistalRules::kConjunctive);
  EXPECT_EQ(
      load_params(write("controllers: [units/l1.yaml]\ndistal_rules: conjunctive_as_own\n")).distal_rules,
      DistalRules::kConjunctiveAsOwn);
  expect_error(write("controllers: [units/l1.yaml]\ndistal_rules: both\n"),
               ":2: distal_rules: expected one_input, conjunctive or conjunctive_as_own");
}

}  // namespace
}  // namespace fzm::arm
