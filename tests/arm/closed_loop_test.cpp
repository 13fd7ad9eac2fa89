// The controller closed around the simulator's core in one process (no DDS,
// same lockstep as fzm-sim + fzm-arm): Fig. 8's constellations and the
// moving post reach the target collision-free with the shipped parameters,
// and propagation off collides in (a) and (b). The DDS versions of these runs
// are in scenario_test.cpp.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <string>

#include "closed_loop.hpp"

namespace fzm::arm {
namespace {

constexpr double kClearance_m = 0.03;  // one link radius

ArmParams shipped() {
  return load_params(std::filesystem::path(FZM_SOURCE_DIR) / "config" / "arm.yaml");
}
std::string scenario(const std::string& name) {
  return (std::filesystem::path(FZM_SOURCE_DIR) / "scenarios" / "arm" / (name + ".yaml")).string();
}

class ArmClosedLoop : public ::testing::TestWithParam<const char*> {};

TEST_P(ArmClosedLoop, ReachesTheTargetWithClearance) {
  const auto r = testing::run_closed_loop(scenario(GetParam()), shipped());
  EXPECT_TRUE(r.goals_met) << "final distance " << r.final_distance_rad << " rad, "
                           << to_string(r.final_state);
  EXPECT_EQ(r.collisions, 0u);
  EXPECT_GE(r.min_clearance_m, kClearance_m);
  EXPECT_EQ(r.final_state, MotionState::kArrived);
}

INSTANTIATE_TEST_SUITE_P(Fig8, ArmClosedLoop,
                         ::testing::Values("adept_a", "adept_b", "adept_c", "adept_moving"));

// The in-process lockstep reproduces fzm-sim + fzm-arm's state hash of
// scenarios/arm/adept_a.expected.json with the shipped parameters
// (distal_rules: one_input): the default form is today's, bit for bit.
TEST(ArmClosedLoop, DefaultFormKeepsTheExpectedStateHash) {
  std::ifstream in(std::filesystem::path(FZM_SOURCE_DIR) / "scenarios" / "arm" / "adept_a.expected.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = "\"state_hash\": \"";
  const auto at = text.find(key);
  ASSERT_NE(at, std::string::npos) << text;
  const std::string expected = text.substr(at + key.size(), 16);
  EXPECT_EQ(shipped().distal_rules, DistalRules::kOneInput);
  EXPECT_EQ(testing::run_closed_loop(scenario("adept_a"), shipped()).state_hash, expected);
}

TEST(ArmClosedLoopPropagation, WithoutItTheArmCollidesInAAndB) {
  for (const char* name : {"adept_a", "adept_b"}) {
    ArmParams p = shipped();
    p.propagation = false;
    const auto off = testing::run_closed_loop(scenario(name), p);
    EXPECT_GT(off.collisions, 0u) << name;
    const auto on = testing::run_closed_loop(scenario(name), shipped());
    EXPECT_EQ(on.collisions, 0u) << name;
    EXPECT_TRUE(on.goals_met) << name;
  }
}

// The same runs with the proximal units' rules in the chapter's conjunctive
// form (docs/arm.md, "The two distal rule forms"), everything else shipped
// (the 0.06 m gate included). Expected outcomes as measured with
// `fzm-arm-loop SCENARIO --distal-rules FORM`; where a form fails a run, the
// case says how, and why.
struct FormCase {
  const char* scenario;
  DistalRules form;
  bool arrives;
  bool collides;
};

void PrintTo(const FormCase& c, std::ostream* os) {
  *os << c.scenario << " " << to_string(c.form);
}

class ArmClosedLoopForms : public ::testing::TestWithParam<FormCase> {};

TEST_P(ArmClosedLoopForms, OutcomeAsMeasured) {
  const FormCase c = GetParam();
  ArmParams p = shipped();
  p.distal_rules = c.form;
  const auto r = testing::run_closed_loop(scenario(c.scenario), p);
  EXPECT_EQ(r.goals_met, c.arrives) << "final distance " << r.final_distance_rad << " rad, "
                                    << to_string(r.final_state);
  EXPECT_EQ(r.final_state, c.arrives ? MotionState::kArrived : MotionState::kStuck);
  if (c.collides) {
    EXPECT_GT(r.collisions, 0u);
  } else {
    EXPECT_EQ(r.collisions, 0u);
    EXPECT_GE(r.min_clearance_m, kClearance_m);
  }
}

std::string form_case_name(const ::testing::TestParamInfo<FormCase>& info) {
  return std::string(info.param.scenario) + "_" + to_string(info.param.form);
}

INSTANTIATE_TEST_SUITE_P(Fig8, ArmClosedLoopForms,
                         ::testing::Values(
                             // The files' knowledge in the conjunctive form ("merged" consequents).
                             FormCase{"adept_a", DistalRules::kConjunctive, true, false},
                             // (b): arrives, but with 4 collisions. A conjunctive rule has one
                             // consequent, the output term nearest to what the one-input rules
                             // average to at full membership: (Ls 0.3 + Rb -0.6) / 2 = -0.15 becomes
                             // Rss -0.1, and the product firings sum to 1, so a distal warning
                             // weighs less than the one-input rule's extra weight gives it. Links
                             // 1-2 are reversed less (the likely cause; not traced step by step).
                             FormCase{"adept_b", DistalRules::kConjunctive, true, true},
                             FormCase{"adept_c", DistalRules::kConjunctive, true, false},
                             FormCase{"adept_moving", DistalRules::kConjunctive, true, false},
                             // A distal link close makes the proximal unit act as if it were itself
                             // that close: never a contact, but (a) and (b) stall (ARM_STUCK) short
                             // of the target, links 1-2 balanced against the posts (the local
                             // minimum the gate of docs/arm.md, "Propagation", avoids for the
                             // one-input form).
                             FormCase{"adept_a", DistalRules::kConjunctiveAsOwn, false, false},
                             FormCase{"adept_b", DistalRules::kConjunctiveAsOwn, false, false},
                             FormCase{"adept_c", DistalRules::kConjunctiveAsOwn, true, false},
                             FormCase{"adept_moving", DistalRules::kConjunctiveAsOwn, true, false}),
                         form_case_name);

// The propagation test for both forms. Off, a proximal unit is told "far"
// for every distal link, where every form is Table 1 alone
// (ArmConjunctive.WithTheDistalLinksClearItIsTableOne): (a) and (b) collide.
// On: the one-input form avoids both; the conjunctive form avoids (a) but not
// (b) (ArmClosedLoopForms above).
TEST(ArmClosedLoopPropagation, BothFormsWithoutItCollideInAAndB) {
  for (const DistalRules form : {DistalRules::kOneInput, DistalRules::kConjunctive}) {
    for (const char* name : {"adept_a", "adept_b"}) {
      ArmParams p = shipped();
      p.distal_rules = form;
      p.propagation = false;
      const auto off = testing::run_closed_loop(scenario(name), p);
      EXPECT_GT(off.collisions, 0u) << name << " " << to_string(form);
      p.propagation = true;
      const auto on = testing::run_closed_loop(scenario(name), p);
      EXPECT_TRUE(on.goals_met) << name << " " << to_string(form);
      const bool expect_contact = form == DistalRules::kConjunctive && std::string(name) == "adept_b";
      EXPECT_EQ(on.collisions > 0, expect_contact) << name << " " << to_string(form) << ": " << on.collisions;
    }
  }
}

}  // namespace
}  // namespace fzm::arm
