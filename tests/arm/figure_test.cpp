// Figures (no DDS): kinematics, which poses are drawn, the PNG itself, and
// world obstacles' footprints.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "fzm/figures/arm.hpp"
#include "fzm/figures/from_msg.hpp"

namespace fzm::figures {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(ArmFigure, ForwardKinematicsOfRelativeJoints) {
  const ArmGeometry arm{{1.0, 2.0}, kPi / 2, {0.5, 0.25}, 0.03};
  // Base turned 90 deg; joint 1 at -90 deg points link 1 along +x; joint 2
  // at +90 deg points link 2 along +y.
  const auto p = forward_kinematics(arm, {-kPi / 2, kPi / 2});
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p[1].x, 1.5, 1e-12);
  EXPECT_NEAR(p[1].y, 2.0, 1e-12);
  EXPECT_NEAR(p[2].x, 1.5, 1e-12);
  EXPECT_NEAR(p[2].y, 2.25, 1e-12);
  EXPECT_THROW(forward_kinematics(arm, {0.0}), FigureError);
}

TEST(ArmFigure, PosesEvenlySpacedInStepWithBothEnds) {
  std::vector<ArmFrame> t;
  for (std::uint64_t k = 0; k <= 100; ++k) t.push_back({k, {0.0}});
  EXPECT_EQ(pose_indices(t, 5), (std::vector<std::size_t>{0, 25, 50, 75, 100}));
  EXPECT_EQ(pose_indices(t, 1), (std::vector<std::size_t>{100}));
  EXPECT_EQ(pose_indices({t[0], t[1]}, 5), (std::vector<std::size_t>{0, 1}));
  EXPECT_TRUE(pose_indices({}, 5).empty());
}

TEST(ArmFigure, WritesAPng) {
  ArmScene s;
  s.title = "test";
  s.arm = {{0, 0}, 0, {0.4, 0.3, 0.1}, 0.03};
  for (int k = 0; k < 50; ++k) {
    s.trajectory.push_back({static_cast<std::uint64_t>(k), {0.02 * k, -0.02 * k, 0.0}});
  }
  s.obstacles.push_back({"post", 0, false, {0.6, 0.1}, 0.05, {}});
  s.obstacles.push_back({"box", 0, false, {}, 0.0, {{0.2, -0.6}, {0.3, -0.6}, {0.3, -0.5}, {0.2, -0.5}}});
  s.obstacles.push_back({"mover", 10, true, {-0.5, 0.0}, 0.05, {}});
  s.target_rad = std::vector<double>{1.0, -1.0, 0.0};
  s.collisions.push_back({0.55, 0.1});
  const auto file = std::filesystem::path(FZM_BINARY_DIR) / "tests-arm-figure" / "figure.png";
  std::filesystem::remove(file);
  write_png(s, file, {.width_px = 300, .height_px = 200, .poses = 4});
  std::ifstream in(file, std::ios::binary);
  unsigned char sig[24] = {};
  in.read(reinterpret_cast<char*>(sig), sizeof sig);
  ASSERT_TRUE(in);
  EXPECT_EQ(sig[1], 'P');
  EXPECT_EQ(sig[2], 'N');
  EXPECT_EQ(sig[3], 'G');
  // IHDR width and height, big-endian.
  EXPECT_EQ((sig[16] << 24) | (sig[17] << 16) | (sig[18] << 8) | sig[19], 300);
  EXPECT_EQ((sig[20] << 24) | (sig[21] << 16) | (sig[22] << 8) | sig[23], 200);

  EXPECT_THROW(write_png(ArmScene{}, file), FigureError);
  EXPECT_THROW(write_png(s, "/proc/no/such/dir/x.png"), FigureError);
}

TEST(ArmFigure, WorldObstacleFootprints) {
  msg::Obstacle box;
  box.id("b");
  box.shape(msg::SHAPE_BOX);
  box.pose().x_m(1.0);
  box.pose().y_m(0.0);
  box.pose().theta_rad(kPi / 2);
  box.size_x_m(0.4);
  box.size_y_m(0.2);
  const ArmObstacle f = arm_obstacle(box, 7);
  ASSERT_EQ(f.polygon.size(), 4u);
  // (-0.2, -0.1) turned 90 deg: (0.1, -0.2), plus the pose.
  EXPECT_NEAR(f.polygon[0].x, 1.1, 1e-12);
  EXPECT_NEAR(f.polygon[0].y, -0.2, 1e-12);
  EXPECT_EQ(f.step, 7u);
  msg::Obstacle post;
  post.shape(msg::SHAPE_CYLINDER);
  post.radius_m(0.05);
  post.pose().x_m(0.3);
  EXPECT_DOUBLE_EQ(arm_obstacle(post, 0).radius_m, 0.05);
  EXPECT_DOUBLE_EQ(arm_obstacle(post, 0).centre.x, 0.3);
}

}  // namespace
}  // namespace fzm::figures
