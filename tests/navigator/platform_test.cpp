// The robot description replaces what the parameters can only assume.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fzm/navigator/platform.hpp"

namespace fzm::navigator {
namespace {

TEST(Platform, TheDescribedSensorRingReplacesTheParametersFootprint) {
  NavigatorParams p;
  p.footprint_radius_m = 0.35;
  p.scan_radius_m = 1.5;
  const NavigatorParams q = for_platform(p, PlatformDescription{0.42}, "fzm/sim/robot_description");
  EXPECT_DOUBLE_EQ(q.footprint_radius_m, 0.42);
  EXPECT_DOUBLE_EQ(q.scan_radius_m, 1.5);  // the rest is the file's
  EXPECT_TRUE(differs(p, PlatformDescription{0.42}));
  EXPECT_FALSE(differs(p, PlatformDescription{0.35}));
}

TEST(Platform, ADescriptionWithoutAUsableRadiusIsRefusedNamingTheField) {
  const NavigatorParams p;
  for (const double bad :
       {0.0, -0.3, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    try {
      (void)for_platform(p, PlatformDescription{bad}, "fzm/sim/robot_description");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const ParamError& e) {
      EXPECT_EQ(e.field(), "footprint_radius_m");
      EXPECT_EQ(e.file(), "fzm/sim/robot_description");
    }
  }
}

}  // namespace
}  // namespace fzm::navigator
