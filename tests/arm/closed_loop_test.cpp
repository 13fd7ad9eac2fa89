// The controller closed around the simulator's core in one process (no DDS,
// same lockstep as fzm-sim + fzm-arm): Fig. 8's constellations and the
// moving post reach the target collision-free with the shipped parameters,
// and propagation off collides in (a) and (b). The DDS versions of these runs
// are in scenario_test.cpp.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace fzm::arm
