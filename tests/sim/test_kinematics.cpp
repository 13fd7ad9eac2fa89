// The two drive models of a mobile robot (docs/sim.md, "Mobile robot"):
// the omnidirectional platform (the chapter's Robuter III), whose velocity
// vector moves toward the commanded one within max_accel * dt, and the
// differential-drive unicycle, whose direction of travel turns at most
// max_turn_rate * dt. The grading tests take the robot from the shipped
// scenarios and the grades from the shipped rule bases, so a change of
// either that merges two grades at the robot fails here (issue 18, item 4).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "fzm/sim/loader.hpp"
#include "fzm/sim/robots.hpp"

namespace fzm::sim {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = FZM_SOURCE_DIR;
constexpr double kDt = 0.05;  // every shipped scenario's step

// The crisp consequents of a shipped Sugeno controller file, by term name.
std::map<std::string, double> consequents(const std::string& file) {
  const YAML::Node root = YAML::LoadFile((kSource / "config/controllers" / file).string());
  std::map<std::string, double> out;
  for (const auto& term : root["outputs"][0]["terms"]) {
    out[term["name"].as<std::string>()] = term["constant"].as<double>();
  }
  return out;
}

RobotSpec robuter() {
  return load_scenario_file((kSource / "scenarios/robuter/local_a.yaml").string()).world.robots.at(0);
}

// The robot after `steps` steps of the same command from `speed` along +x.
struct Motion {
  double heading = 0.0;
  double speed = 0.0;
  Vec2 position;
};
Motion drive(const RobotSpec& spec, double speed, double delta_heading, double delta_speed, int steps) {
  RobotSpec s = spec;
  s.start = Pose2{};
  s.start_speed_mps = speed;
  s.command_timeout_s = 10.0;
  MobileRobot r(s);
  for (int k = 0; k < steps; ++k) {
    EXPECT_TRUE(r.command({static_cast<std::uint64_t>(k), delta_heading, delta_speed, 0.5}, k * kDt));
    r.integrate(k * kDt, kDt);
  }
  return {r.pose().theta, r.speed(), r.pose().position()};
}

TEST(Kinematics, ShippedRobutersAreOmnidirectional) {
  for (const char* name : {"local_a", "local_b", "local_c", "local_d", "trap_u"}) {
    const RobotSpec r =
        load_scenario_file((kSource / "scenarios/robuter" / (std::string(name) + ".yaml")).string())
            .world.robots.at(0);
    EXPECT_EQ(r.kinematics, Kinematics::kOmni) << name;
  }
  for (const char* world : {"scenarios/office/world.yaml", "scenarios/office/two_robots/world.yaml"}) {
    for (const RobotSpec& r : load_world_file((kSource / world).string()).robots) {
      EXPECT_EQ(r.kinematics, Kinematics::kOmni) << world << " " << r.id;
    }
  }
}

// Table 2's steering grades small, big and very big, held for 0.3 s from
// 0.2 m/s (the speed Table 3 leaves the robot near an obstacle): three
// different headings, speeds and places. The unicycle at 90 deg/s cannot
// tell them apart: each is cut to 0.0785 rad a step.
TEST(Kinematics, OmniSteeringGradesGiveThreeDistinctMotions) {
  const auto steer = consequents("steering.yaml");
  const RobotSpec omni = robuter();
  for (const char* side : {"left", "right"}) {
    std::vector<Motion> seen;
    for (const char* grade : {"_small", "_big", "_very_big"}) {
      seen.push_back(drive(omni, 0.2, steer.at(side + std::string(grade)), 0.0, 6));
    }
    for (std::size_t i = 0; i + 1 < seen.size(); ++i) {
      const Motion& a = seen[i];
      const Motion& b = seen[i + 1];
      // Larger grade: turned further, and slowed more (the vector limit
      // trades speed for direction).
      EXPECT_GT(std::abs(b.heading) - std::abs(a.heading), 0.1) << side << " grade " << i;
      EXPECT_GT(a.speed - b.speed, 0.004) << side << " grade " << i;
      EXPECT_GT(norm(a.position - b.position), 0.005) << side << " grade " << i;
    }
  }
  // At cruise (0.5 m/s) the grades still differ at the robot, by the speed
  // each sheds while it turns at the vector limit.
  std::vector<Motion> cruise;
  for (const char* grade : {"left_small", "left_big", "left_very_big"}) {
    cruise.push_back(drive(omni, 0.5, steer.at(grade), 0.0, 6));
  }
  EXPECT_GT(cruise[0].speed - cruise[1].speed, 0.02);
  EXPECT_GT(cruise[1].speed - cruise[2].speed, 0.02);

  RobotSpec unicycle = omni;
  unicycle.kinematics = Kinematics::kUnicycle;
  unicycle.max_turn_rate_radps = std::numbers::pi / 2;
  const Motion small = drive(unicycle, 0.2, steer.at("left_small"), 0.0, 6);
  const Motion very_big = drive(unicycle, 0.2, steer.at("left_very_big"), 0.0, 6);
  EXPECT_DOUBLE_EQ(small.heading, very_big.heading);
  EXPECT_NEAR(small.heading, 6 * std::numbers::pi / 2 * kDt, 1e-12);
}

// Table 3's grades negative_high, negative and negative_low (and the
// positive ones): six different speeds after one step from 0.3 m/s. With
// the old 0.5 m/s^2, negative_high was cut to negative.
TEST(Kinematics, OmniAccelerationGradesGiveDistinctSpeeds) {
  const auto accel = consequents("velocity.yaml");
  const RobotSpec omni = robuter();
  std::vector<double> speeds;
  for (const char* grade :
       {"negative_high", "negative", "negative_low", "positive_low", "positive", "positive_high"}) {
    const double a = accel.at(grade);
    ASSERT_LE(std::abs(a), omni.max_accel_mps2) << grade << ": beyond the platform, cut to its limit";
    const Motion m = drive(omni, 0.3, 0.0, a * kDt, 1);
    EXPECT_NEAR(m.speed, 0.3 + a * kDt, 1e-12) << grade;
    speeds.push_back(m.speed);
  }
  for (std::size_t i = 0; i + 1 < speeds.size(); ++i) EXPECT_GT(speeds[i + 1] - speeds[i], 0.005);
}

TEST(Kinematics, OmniVectorChangeStaysWithinTheAccelerationLimit) {
  const RobotSpec omni = robuter();
  const double limit = omni.max_accel_mps2 * kDt;
  for (double speed : {0.0, 0.05, 0.3, 0.6}) {
    for (double dh : {-3.0, -0.6, -0.05, 0.0, 0.15, 1.0, 3.1}) {
      for (double dv : {-0.6, -0.05, 0.0, 0.02, 0.6}) {
        const Motion m = drive(omni, speed, dh, dv, 1);
        const Vec2 before{speed, 0.0};
        const Vec2 after{m.speed * std::cos(m.heading), m.speed * std::sin(m.heading)};
        EXPECT_LE(norm(after - before), limit + 1e-12) << speed << " " << dh << " " << dv;
        EXPECT_GE(m.speed, 0.0);
        EXPECT_LE(m.speed, omni.max_speed_mps);
      }
    }
  }
}

TEST(Kinematics, OmniWithinTheLimitFollowsTheCommandExactly) {
  const RobotSpec omni = robuter();
  // 0.04 m/s turned by 0.6 rad: a change of 2 * 0.04 * sin(0.3) = 0.024 m/s < 0.05.
  const Motion m = drive(omni, 0.04, 0.6, 0.0, 1);
  EXPECT_NEAR(m.heading, 0.6, 1e-12);
  EXPECT_NEAR(m.speed, 0.04, 1e-12);
  EXPECT_NEAR(m.position.x, 0.04 * std::cos(0.6) * kDt, 1e-12);
  EXPECT_NEAR(m.position.y, 0.04 * std::sin(0.6) * kDt, 1e-12);
  // At rest the platform sets off in any direction: the heading takes the
  // command whole, even with no speed asked.
  EXPECT_NEAR(drive(omni, 0.0, -2.5, 0.0, 1).heading, -2.5, 1e-12);
  const Motion off = drive(omni, 0.0, 1.2, 0.03, 1);
  EXPECT_NEAR(off.heading, 1.2, 1e-12);
  EXPECT_NEAR(off.speed, 0.03, 1e-12);
}

TEST(Kinematics, OmniBacksUpAlongItsDirectionOfTravel) {
  RobotSpec omni = robuter();
  omni.min_speed_mps = -0.3;
  const Motion m = drive(omni, 0.0, 0.0, -0.04, 1);
  EXPECT_NEAR(m.speed, -0.04, 1e-12);
  EXPECT_NEAR(m.heading, 0.0, 1e-12);
  EXPECT_NEAR(m.position.x, -0.04 * kDt, 1e-12);
  // Backing at 0.2 m/s and steering: the direction of travel turns, the speed stays negative.
  const Motion turned = drive(omni, -0.2, 0.1, 0.0, 1);
  EXPECT_LT(turned.speed, 0.0);
  EXPECT_NEAR(turned.heading, 0.1, 1e-9);
}

TEST(Kinematics, UnicycleTurnsAtItsRateAndAcceleratesOnItsOwn) {
  RobotSpec r = robuter();
  r.kinematics = Kinematics::kUnicycle;
  r.max_turn_rate_radps = 1.0;
  r.max_accel_mps2 = 0.5;
  // Both limits apply each on its own: 0.05 rad and 0.025 m/s a step.
  const Motion m = drive(r, 0.4, 0.6, 0.1, 1);
  EXPECT_NEAR(m.heading, 0.05, 1e-12);
  EXPECT_NEAR(m.speed, 0.425, 1e-12);
  EXPECT_NEAR(m.position.x, 0.425 * std::cos(0.05) * kDt, 1e-12);
  // A unicycle at rest turns in place at its rate.
  EXPECT_NEAR(drive(r, 0.0, -2.5, 0.0, 1).heading, -0.05, 1e-12);
}

}  // namespace
}  // namespace fzm::sim
