// Every membership equation of the chapter, checked against values worked
// out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fzm/fuzzy/term.hpp"

namespace fzm::fuzzy {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Eq. (6)/(12): ml = 0, mcl = 1, mcr = 3, mr = 4.
TEST(Terms, ChapterTrapezoidEq6) {
  const Shape t = Trapezoid{0, 1, 3, 4};
  EXPECT_EQ(membership(t, -1.0), 0.0);
  EXPECT_EQ(membership(t, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(membership(t, 0.25), 0.25);  // (d - ml) / (mcl - ml)
  EXPECT_EQ(membership(t, 1.0), 1.0);
  EXPECT_EQ(membership(t, 2.0), 1.0);
  EXPECT_EQ(membership(t, 3.0), 1.0);
  EXPECT_DOUBLE_EQ(membership(t, 3.75), 0.25);  // (d - mr) / (mcr - mr)
  EXPECT_EQ(membership(t, 4.0), 0.0);
  EXPECT_EQ(membership(t, 9.0), 0.0);
}

// Eq. (1) as printed has min(..., 0), which is never positive: the rising
// side would read 0 instead of 0.5. The evident intent (max) is implemented.
TEST(Terms, Eq1MinIsReadAsMax) {
  const Shape t = Trapezoid{-2, -1, 1, 2};
  EXPECT_DOUBLE_EQ(membership(t, -1.5), 0.5);
  EXPECT_DOUBLE_EQ(membership(t, 1.5), 0.5);
}

TEST(Terms, AsymmetricTrapezoidWithVerticalSide) {
  // close_left of the arm: rises from -0.2 to -0.1, 1 up to contact at 0.
  const Shape t = Trapezoid{-0.2, -0.1, 0.0, 0.0};
  EXPECT_NEAR(membership(t, -0.15), 0.5, 1e-15);
  EXPECT_EQ(membership(t, -0.05), 1.0);
  EXPECT_EQ(membership(t, 0.0), 1.0);
  EXPECT_EQ(membership(t, 1e-12), 0.0);
}

TEST(Terms, TriangleIsTrapezoidWithEqualPlateauEnds) {
  const Shape tri = Triangle{0, 1, 3};
  const Shape trap = Trapezoid{0, 1, 1, 3};
  EXPECT_DOUBLE_EQ(membership(tri, 0.25), 0.25);
  EXPECT_EQ(membership(tri, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(membership(tri, 2.0), 0.5);
  for (double x = -1; x <= 4; x += 0.125) EXPECT_EQ(membership(tri, x), membership(trap, x)) << x;
}

// Eqs. (2), (7), (13): 1 up to mcr, then (d - mr) / (mcr - mr).
TEST(Terms, LeftShoulderEq7) {
  const Shape t = LeftShoulder{1, 3};
  EXPECT_EQ(membership(t, -1e9), 1.0);
  EXPECT_EQ(membership(t, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(membership(t, 2.0), 0.5);
  EXPECT_DOUBLE_EQ(membership(t, 2.5), 0.25);
  EXPECT_EQ(membership(t, 3.0), 0.0);
  EXPECT_EQ(membership(t, 1e9), 0.0);
}

// Eqs. (3), (8), (14): (d - ml) / (mcl - ml) up to mcl, then 1.
TEST(Terms, RightShoulderEq8) {
  const Shape t = RightShoulder{1, 3};
  EXPECT_EQ(membership(t, -1e9), 0.0);
  EXPECT_EQ(membership(t, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(membership(t, 1.5), 0.25);
  EXPECT_EQ(membership(t, 3.0), 1.0);
  EXPECT_EQ(membership(t, 1e9), 1.0);
}

TEST(Terms, OtherShapes) {
  EXPECT_EQ(membership(Rectangle{1, 2}, 1.0), 1.0);
  EXPECT_EQ(membership(Rectangle{1, 2}, 2.0), 1.0);
  EXPECT_EQ(membership(Rectangle{1, 2}, 2.001), 0.0);
  EXPECT_DOUBLE_EQ(membership(Gaussian{0, 1}, 1.0), std::exp(-0.5));
  EXPECT_DOUBLE_EQ(membership(Gaussian{2, 0.5}, 2.5), std::exp(-0.5));
  EXPECT_DOUBLE_EQ(membership(Bell{0, 2, 1}, 2.0), 0.5);
  EXPECT_DOUBLE_EQ(membership(Bell{0, 2, 1}, 4.0), 0.2);
  EXPECT_DOUBLE_EQ(membership(Sigmoid{0, 2}, 0.0), 0.5);
  EXPECT_DOUBLE_EQ(membership(Sigmoid{0, 2}, 1.0), 1.0 / (1.0 + std::exp(-2.0)));
}

TEST(Terms, NaNIsNotAMember) {
  EXPECT_EQ(membership(Trapezoid{0, 1, 2, 3}, kNaN), 0.0);
  EXPECT_EQ(membership(LeftShoulder{0, 1}, kNaN), 0.0);
  EXPECT_EQ(membership(Gaussian{0, 1}, kNaN), 0.0);
}

TEST(Terms, SupportBoundsTheNonZeroPart) {
  EXPECT_EQ(support(Trapezoid{0, 1, 2, 3}).lo, 0.0);
  EXPECT_EQ(support(Trapezoid{0, 1, 2, 3}).hi, 3.0);
  EXPECT_EQ(support(LeftShoulder{1, 2}).lo, -kInf);
  EXPECT_EQ(support(LeftShoulder{1, 2}).hi, 2.0);
  EXPECT_EQ(support(RightShoulder{1, 2}).hi, kInf);
  EXPECT_EQ(support(Gaussian{0, 1}).lo, -kInf);
}

TEST(Terms, CheckShapeRejectsBadParameters) {
  EXPECT_EQ(check_shape(Trapezoid{0, 1, 2, 3}), "");
  EXPECT_NE(check_shape(Trapezoid{0, 2, 1, 3}), "");
  EXPECT_NE(check_shape(Triangle{0, 3, 1}), "");
  EXPECT_NE(check_shape(LeftShoulder{1, 1}), "");
  EXPECT_NE(check_shape(RightShoulder{2, 1}), "");
  EXPECT_NE(check_shape(Gaussian{0, 0}), "");
  EXPECT_NE(check_shape(Trapezoid{0, 1, 2, kInf}), "");
  EXPECT_EQ(shape_name(LeftShoulder{0, 1}), "left_shoulder");
  EXPECT_FALSE(is_membership(Constant{1}));
  EXPECT_TRUE(is_membership(Bell{0, 1, 1}));
}

}  // namespace
}  // namespace fzm::fuzzy
