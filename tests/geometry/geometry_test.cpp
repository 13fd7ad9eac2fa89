// fzm_geometry against values worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "fzm/geometry/eigen.hpp"
#include "fzm/geometry/geometry.hpp"

namespace fzm::geometry {
namespace {

constexpr double kPi = std::numbers::pi;

// ------------------------------------------------------------------ Vec2

TEST(GeometryVec2, BothScalarSpellingsAgree) {
  const Vec2 v{1.5, -2.0};
  EXPECT_EQ(v * 2.0, (Vec2{3.0, -4.0}));
  EXPECT_EQ(2.0 * v, v * 2.0);
  EXPECT_EQ((v + Vec2{0.5, 2.0}), (Vec2{2.0, 0.0}));
  EXPECT_EQ((v - Vec2{0.5, 2.0}), (Vec2{1.0, -4.0}));
}

TEST(GeometryVec2, DotCrossNorm) {
  EXPECT_DOUBLE_EQ(dot({1, 2}, {3, 4}), 11.0);
  EXPECT_DOUBLE_EQ(cross({1, 0}, {0, 1}), 1.0);  // +y is CCW of +x
  EXPECT_DOUBLE_EQ(cross({0, 1}, {1, 0}), -1.0);
  EXPECT_DOUBLE_EQ(norm({3, 4}), 5.0);
  EXPECT_DOUBLE_EQ(distance({1, 1}, {4, 5}), 5.0);
}

TEST(GeometryVec2, RotateAndHeading) {
  const Vec2 r = rotate({1, 0}, kPi / 2);
  EXPECT_NEAR(r.x, 0.0, 1e-15);
  EXPECT_NEAR(r.y, 1.0, 1e-15);
  const Vec2 h = heading(kPi);
  EXPECT_NEAR(h.x, -1.0, 1e-15);
  EXPECT_NEAR(h.y, 0.0, 1e-15);
}

// ---------------------------------------------------------------- angles

TEST(GeometryAngle, WrapIntoHalfOpenRange) {
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);   // pi is in the range
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);  // -pi is not: it becomes pi
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi / 2 - 2 * kPi), -kPi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(wrap_angle(0.0), 0.0);
  EXPECT_NEAR(wrap_angle(2 * kPi + 0.25), 0.25, 1e-12);
  EXPECT_NEAR(wrap_angle(-0.25 - 4 * kPi), -0.25, 1e-12);
  // Just inside -pi stays; just past pi comes round to near -pi.
  EXPECT_NEAR(wrap_angle(-kPi + 1e-9), -kPi + 1e-9, 1e-12);
  EXPECT_NEAR(wrap_angle(kPi + 1e-9), -kPi + 1e-9, 1e-12);
}

TEST(GeometryAngle, DegreesAndRadians) {
  static_assert(deg2rad(180.0) == kPi);
  EXPECT_DOUBLE_EQ(deg2rad(90.0), kPi / 2);
  EXPECT_DOUBLE_EQ(deg2rad(-45.0), -kPi / 4);
  EXPECT_DOUBLE_EQ(rad2deg(kPi / 2), 90.0);
  EXPECT_DOUBLE_EQ(rad2deg(deg2rad(11.25)), 11.25);
}

// ----------------------------------------------------------------- poses

TEST(GeometryPose2, ApplyRotatesThenTranslates) {
  // C1's frame of docs/office.md: origin (8, 0), turned +90 deg. Local (2.5, 1) is global (7, 2.5).
  const Pose2 c1{8.0, 0.0, kPi / 2};
  const Vec2 g = apply(c1, {2.5, 1.0});
  EXPECT_NEAR(g.x, 7.0, 1e-12);
  EXPECT_NEAR(g.y, 2.5, 1e-12);
  EXPECT_EQ((c1.apply({2.5, 1.0})), g);  // member and free function are one formula
  const Vec2 back = apply(inverse(c1), g);
  EXPECT_NEAR(back.x, 2.5, 1e-12);
  EXPECT_NEAR(back.y, 1.0, 1e-12);
}

TEST(GeometryPose2, ComposeWithInverseIsIdentity) {
  const Pose2 t{3.0, -2.0, 0.7};
  for (const Pose2& id : {compose(t, inverse(t)), compose(inverse(t), t)}) {
    EXPECT_NEAR(id.x, 0.0, 1e-12);
    EXPECT_NEAR(id.y, 0.0, 1e-12);
    EXPECT_NEAR(id.theta, 0.0, 1e-12);
  }
}

TEST(GeometryPose2, ComposeChainsFramesAndWrapsTheHeading) {
  // B is 2 m along A's x, turned +90 deg; C is 1 m along B's x, turned +135 deg.
  // C's origin in A: (2, 1); its heading 225 deg, wrapped to -135 deg.
  const Pose2 ab{2.0, 0.0, kPi / 2};
  const Pose2 bc{1.0, 0.0, 3 * kPi / 4};
  const Pose2 ac = compose(ab, bc);
  EXPECT_NEAR(ac.x, 2.0, 1e-12);
  EXPECT_NEAR(ac.y, 1.0, 1e-12);
  EXPECT_NEAR(ac.theta, -3 * kPi / 4, 1e-12);
  // Round trip: (A->B)^-1 * (A->C) = B->C.
  const Pose2 back = compose(inverse(ab), ac);
  EXPECT_NEAR(back.x, bc.x, 1e-12);
  EXPECT_NEAR(back.y, bc.y, 1e-12);
  EXPECT_NEAR(back.theta, bc.theta, 1e-12);
}

TEST(GeometryPose2, InverseOfATurnedFrame) {
  // B at (1, 2) turned +90 deg in A; A's origin seen from B is (-2, 1), turned -90 deg.
  const Pose2 ba = inverse({1.0, 2.0, kPi / 2});
  EXPECT_NEAR(ba.x, -2.0, 1e-12);
  EXPECT_NEAR(ba.y, 1.0, 1e-12);
  EXPECT_NEAR(ba.theta, -kPi / 2, 1e-12);
}

// ------------------------------------------------------------------ rays

TEST(GeometryRay, HitsACircleFromOutsideAndInside) {
  // From the origin along +x to a circle of radius 1 centred at (5, 0): t = 4.
  EXPECT_DOUBLE_EQ(*ray_circle({0, 0}, {1, 0}, {5, 0}, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(*ray_circle({5, 0.5}, {1, 0}, {5, 0}, 1.0), 0.0);  // starts inside
  EXPECT_FALSE(ray_circle({0, 0}, {-1, 0}, {5, 0}, 1.0));             // pointing away
  EXPECT_FALSE(ray_circle({0, 0}, {0, 1}, {5, 0}, 1.0));              // passes by
}

TEST(GeometryRay, HitsASegmentWithinItsEnds) {
  EXPECT_DOUBLE_EQ(*ray_segment({0, 0}, {1, 0}, {3, -1}, {3, 1}), 3.0);
  EXPECT_DOUBLE_EQ(*ray_segment({0, 0}, {1, 0}, {3, 0}, {3, 1}), 3.0);  // at an end
  EXPECT_FALSE(ray_segment({0, 0}, {1, 0}, {3, 0.5}, {3, 1}));          // above it
  EXPECT_FALSE(ray_segment({0, 0}, {-1, 0}, {3, -1}, {3, 1}));          // behind
  EXPECT_FALSE(ray_segment({0, 0}, {1, 0}, {1, 0}, {4, 0}));            // parallel (collinear)
}

TEST(GeometryRay, HitsThePolygonsNearestEdge) {
  const std::vector<Vec2> square{{2, -1}, {4, -1}, {4, 1}, {2, 1}};
  EXPECT_DOUBLE_EQ(*ray_polygon({0, 0}, {1, 0}, square), 2.0);
  EXPECT_DOUBLE_EQ(*ray_polygon({3, 0}, {1, 0}, square), 0.0);  // starts inside
  EXPECT_FALSE(ray_polygon({0, 0}, {0, 1}, square));
  // At 45 deg from (0, -2.5): passes below the corner (2, -1), enters the left edge at (2, -0.5).
  const double s = std::sqrt(0.5);
  EXPECT_NEAR(*ray_polygon({0, -2.5}, {s, s}, square), 2 * std::sqrt(2.0), 1e-12);
}

// -------------------------------------------------------------- polygons

TEST(GeometryPolygon, PointInPolygon) {
  const std::vector<Vec2> square{{0, 0}, {4, 0}, {4, 2}, {0, 2}};
  EXPECT_TRUE(point_in_polygon({1, 1}, square));
  EXPECT_FALSE(point_in_polygon({5, 1}, square));
  EXPECT_FALSE(point_in_polygon({1, -0.1}, square));
  // Concave: the L's notch is outside.
  const std::vector<Vec2> l_shape{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}};
  EXPECT_TRUE(point_in_polygon({0.5, 3}, l_shape));
  EXPECT_TRUE(point_in_polygon({3, 0.5}, l_shape));
  EXPECT_FALSE(point_in_polygon({2, 2}, l_shape));
  EXPECT_FALSE(point_in_polygon({1, 1}, std::vector<Vec2>{}));
}

TEST(GeometryPolygon, ConvexCounterClockwise) {
  const std::vector<Vec2> ccw{{0, 0}, {4, 0}, {4, 2}, {0, 2}};
  const std::vector<Vec2> cw{{0, 0}, {0, 2}, {4, 2}, {4, 0}};
  const std::vector<Vec2> l_shape{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}};
  EXPECT_TRUE(is_convex_ccw(ccw));
  EXPECT_FALSE(is_convex_ccw(cw));
  EXPECT_FALSE(is_convex_ccw(l_shape));
  EXPECT_TRUE(is_convex_ccw(std::vector<Vec2>{{0, 0}, {1, 0}, {0, 1}}));
  EXPECT_FALSE(is_convex_ccw(std::vector<Vec2>{{0, 0}, {1, 0}}));  // not a polygon
}

TEST(GeometryPolygon, AreaCentroidDistance) {
  const std::vector<Vec2> square{{0, 0}, {4, 0}, {4, 2}, {0, 2}};
  EXPECT_DOUBLE_EQ(signed_area(square), 8.0);
  EXPECT_DOUBLE_EQ(signed_area(std::vector<Vec2>(square.rbegin(), square.rend())), -8.0);
  const Vec2 c = centroid(square);
  EXPECT_DOUBLE_EQ(c.x, 2.0);
  EXPECT_DOUBLE_EQ(c.y, 1.0);
  // Degenerate (no area): the vertex mean.
  const Vec2 m = centroid(std::vector<Vec2>{{0, 0}, {2, 0}, {4, 0}});
  EXPECT_DOUBLE_EQ(m.x, 2.0);
  EXPECT_DOUBLE_EQ(m.y, 0.0);
  EXPECT_DOUBLE_EQ(distance_to_boundary(square, {1, 0.5}), 0.5);
  EXPECT_DOUBLE_EQ(distance_to_boundary(square, {6, 1}), 2.0);
}

TEST(GeometrySegment, ClosestPointIsClampedToTheEnds) {
  EXPECT_EQ((closest_on_segment({1, 3}, {0, 0}, {2, 0})), (Vec2{1, 0}));
  EXPECT_EQ((closest_on_segment({-1, 1}, {0, 0}, {2, 0})), (Vec2{0, 0}));
  EXPECT_EQ((closest_on_segment({5, 1}, {0, 0}, {2, 0})), (Vec2{2, 0}));
  EXPECT_EQ((closest_on_segment({5, 1}, {1, 1}, {1, 1})), (Vec2{1, 1}));  // a point
  EXPECT_DOUBLE_EQ(distance_to_segment({5, 4}, {0, 0}, {2, 0}), 5.0);
}

// ----------------------------------------------------------------- Eigen

TEST(GeometryEigen, ConversionsAgreeWithApply) {
  const Vec2 v{1.5, -2.0};
  EXPECT_EQ(from_eigen(to_eigen(v)), v);
  EXPECT_EQ(from_eigen(Eigen::Vector3d(1.5, -2.0, 7.0)), v);
  const Pose2 p{8.0, 0.0, kPi / 2};
  const Vec2 by_eigen = from_eigen(Eigen::Vector2d(to_eigen(p) * to_eigen(Vec2{2.5, 1.0})));
  EXPECT_NEAR(by_eigen.x, 7.0, 1e-12);
  EXPECT_NEAR(by_eigen.y, 2.5, 1e-12);
  const Eigen::Vector3d lifted = to_isometry3(p, 0.25) * Eigen::Vector3d(2.5, 1.0, 0.0);
  EXPECT_NEAR(lifted.x(), 7.0, 1e-12);
  EXPECT_NEAR(lifted.y(), 2.5, 1e-12);
  EXPECT_NEAR(lifted.z(), 0.25, 1e-12);
}

}  // namespace
}  // namespace fzm::geometry
