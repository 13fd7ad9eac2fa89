#include "fzm/planner/geometry.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "fzm/planner/polygon.hpp"

namespace fzm::planner {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(PlannerGeometry, ComposeWithInverseIsIdentity) {
  const Pose2 t{3.0, -2.0, 0.7};
  const Pose2 id = compose(t, inverse(t));
  EXPECT_NEAR(id.x, 0.0, 1e-12);
  EXPECT_NEAR(id.y, 0.0, 1e-12);
  EXPECT_NEAR(id.theta, 0.0, 1e-12);
}

TEST(PlannerGeometry, ApplyRotatesThenTranslates) {
  // C1's frame of docs/office.md: origin (8, 0), turned +90 deg. Local (2.5, 1) is global (7, 2.5).
  const Pose2 c1{8.0, 0.0, kPi / 2};
  const Vec2 g = apply(c1, {2.5, 1.0});
  EXPECT_NEAR(g.x, 7.0, 1e-12);
  EXPECT_NEAR(g.y, 2.5, 1e-12);
  const Vec2 back = apply(inverse(c1), g);
  EXPECT_NEAR(back.x, 2.5, 1e-12);
  EXPECT_NEAR(back.y, 1.0, 1e-12);
}

TEST(PlannerGeometry, WrapAngleIntoHalfOpenRange) {
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi / 2 - 2 * kPi), -kPi / 2, 1e-12);
}

TEST(PlannerPolygon, AreaContainsCentroidDistance) {
  const std::vector<Vec2> square{{0, 0}, {4, 0}, {4, 2}, {0, 2}};
  EXPECT_DOUBLE_EQ(signed_area(square), 8.0);
  EXPECT_TRUE(contains(square, {1, 1}));
  EXPECT_FALSE(contains(square, {5, 1}));
  EXPECT_FALSE(contains(square, {1, -0.1}));
  const Vec2 c = centroid(square);
  EXPECT_DOUBLE_EQ(c.x, 2.0);
  EXPECT_DOUBLE_EQ(c.y, 1.0);
  EXPECT_DOUBLE_EQ(distance_to_boundary(square, {1, 0.5}), 0.5);
  EXPECT_DOUBLE_EQ(distance_to_boundary(square, {6, 1}), 2.0);
  const std::vector<Vec2> l_shape{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}};
  EXPECT_TRUE(contains(l_shape, {0.5, 3}));
  EXPECT_FALSE(contains(l_shape, {2, 2}));
}

}  // namespace
}  // namespace fzm::planner
