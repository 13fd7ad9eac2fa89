// The planner's DDS edge (dds/src/convert.cpp), without DDS entities: how a
// step blocked by an obstacle and the navigator's tracks cross the wire.
#include <gtest/gtest.h>

#include "convert.hpp"

namespace fzm::planner {
namespace {

using namespace dds_edge;

StepReport blocked(std::string gateway, std::string reason, bool obstacle) {
  StepReport r;
  r.state = StepState::kBlocked;
  r.blocked_gateway = std::move(gateway);
  r.reason = std::move(reason);
  r.obstacle = obstacle;
  return r;
}

TEST(PlannerConvert, AnObstacleBlockCrossesTheWireInTheReasonsFirstWords) {
  // The Executor's own reason begins with the mark: sent as it is.
  const auto m =
      to_msg("r1", blocked("D7", "obstacle in D7: track 4 has stood at (20.10, 8.20) for 3.0 s", true));
  EXPECT_EQ(m.reason(), "obstacle in D7: track 4 has stood at (20.10, 8.20) for 3.0 s");
  EXPECT_TRUE(from_msg(m).obstacle);
  // A reason without it gets it.
  const auto bare = to_msg("r1", blocked("D7", "a walker", true));
  EXPECT_EQ(bare.reason(), "obstacle in D7: a walker");
  EXPECT_TRUE(from_msg(bare).obstacle);
  // A closed door is no obstacle; nor is a mark naming another gateway, or a step not blocked.
  EXPECT_FALSE(from_msg(to_msg("r1", blocked("D7", "D7 is closed", false))).obstacle);
  EXPECT_FALSE(from_msg(to_msg("r1", blocked("D5", "obstacle in D7: track 4", false))).obstacle);
  StepReport active = blocked("", "obstacle in : x", false);
  active.state = StepState::kActive;
  EXPECT_FALSE(from_msg(to_msg("r1", active)).obstacle);
}

TEST(PlannerConvert, TracksKeepIdPositionVelocityFlagAndSize) {
  msg::TrackedObstacles m;
  m.robot_id("r1");
  msg::TrackedObstacle t;
  t.id(7);
  t.position().x_m(6.0);
  t.position().y_m(9.7);
  t.vx_mps(-0.2);
  t.vy_mps(0.1);
  t.moving(true);
  t.size_m(0.45);
  m.tracks().push_back(t);
  const auto v = from_msg(m);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].id, 7u);
  EXPECT_DOUBLE_EQ(v[0].position.x, 6.0);
  EXPECT_DOUBLE_EQ(v[0].position.y, 9.7);
  EXPECT_DOUBLE_EQ(v[0].velocity.x, -0.2);
  EXPECT_DOUBLE_EQ(v[0].velocity.y, 0.1);
  EXPECT_TRUE(v[0].moving);
  EXPECT_DOUBLE_EQ(v[0].size_m, 0.45);
}

}  // namespace
}  // namespace fzm::planner
