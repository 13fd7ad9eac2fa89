// The tracker of moving obstacles (issue 19) without DDS: clustering of the
// ring, known synthetic motions seen by a simulated ring (exact ray casts
// against circles and segments, below), crossing tracks, occlusion, static
// structure, time to collision against hand-computed values, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "fzm/navigator/tracker.hpp"
#include "moving_world.hpp"

namespace fzm::navigator {
namespace {

using Eigen::Vector2d;
constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDt = 0.05;  // 20 Hz, the simulator's step

using namespace moving_world;

// The robot's path: position and heading at time t.
struct Robot {
  Vector2d start = Vector2d::Zero();
  Vector2d velocity = Vector2d::Zero();
  double heading = 0.0;
  double turn_rate = 0.0;
  Vector2d at(double t) const { return start + t * velocity; }
  double heading_at(double t) const { return heading + turn_rate * t; }
};

void run(Tracker& tr, const World& w, const Robot& r, const Ring& ring, int steps, int first = 0) {
  for (int k = first; k < first + steps; ++k) {
    const double t = k * kDt;
    const Vector2d p = r.at(t);
    const Scan s = scan(w, t, p, r.heading_at(t), ring);
    tr.update(s.view, p.x(), p.y(), r.heading_at(t), t);
  }
}

// The track nearest to a point (nullptr when none within max_m).
const Track* near(const Tracker& tr, const Vector2d& p, double max_m = 0.6) {
  const Track* best = nullptr;
  double d = max_m;
  for (const Track& t : tr.tracks()) {
    const double e = (t.position - p).norm();
    if (e < d) {
      d = e;
      best = &t;
    }
  }
  return best;
}

// --------------------------------------------------------------- clustering

// 16 beams from -pi; beam 8 points along +x. Beams 7, 8, 9 see a small body
// at 1.0 (the beams around it see nothing): one candidate of three points.
// Beams 0..3 see a straight wall: not a candidate.
TEST(NavTracker, ClustersAForegroundBodyNotAWall) {
  TrackerParams p;
  p.max_range_m = 4.0;
  Tracker tr(p);
  std::vector<float> r(16, std::numeric_limits<float>::infinity());
  r[8] = 1.0f;
  // A wall x = -1.5 seen by beams 0 (-pi), 1, 2, 14, 15 (angles from -pi).
  for (int i : {0, 1, 2, 14, 15}) {
    const double a = -kPi + i * 2 * kPi / 16;
    r[static_cast<std::size_t>(i)] = static_cast<float>(-1.5 / std::cos(a) - 0.35);
  }
  const ScanView v{-kPi, 2 * kPi / 16, 0.02, 5.0, r};
  tr.update(v, 0, 0, 0, 0);
  ASSERT_EQ(tr.clusters().size(), 2u);
  // The wall's cluster runs across the ring's seam (14, 15, 0, 1, 2).
  const Cluster& wall = tr.clusters()[0].beams == 5 ? tr.clusters()[0] : tr.clusters()[1];
  const Cluster& body = tr.clusters()[0].beams == 5 ? tr.clusters()[1] : tr.clusters()[0];
  EXPECT_EQ(wall.beams, 5u);
  EXPECT_EQ(wall.first_beam, 14u);
  EXPECT_FALSE(wall.candidate);
  EXPECT_EQ(body.beams, 1u);
  EXPECT_TRUE(body.candidate);
  EXPECT_NEAR(body.centroid.x(), 1.35, 1e-6);
  EXPECT_NEAR(body.centroid.y(), 0.0, 1e-6);
  ASSERT_EQ(tr.tracks().size(), 1u);
  EXPECT_EQ(tr.tracks()[0].id, 1u);
  EXPECT_FALSE(tr.tracks()[0].confirmed);
}

// Two returns of neighbouring beams 1.1 m apart in range (a jump) are two
// clusters; the nearer stands out, the farther has a nearer neighbour.
TEST(NavTracker, AJumpInRangeSplitsClusters) {
  Tracker tr(TrackerParams{});
  std::vector<float> r(16, std::numeric_limits<float>::infinity());
  r[8] = 1.0f;
  r[9] = 2.1f;
  tr.update({-kPi, 2 * kPi / 16, 0.02, 5.0, r}, 0, 0, 0, 0);
  ASSERT_EQ(tr.clusters().size(), 2u);
  EXPECT_TRUE(tr.clusters()[0].candidate);
  EXPECT_FALSE(tr.clusters()[1].candidate);
}

TEST(NavTracker, RejectsBadParameters) {
  TrackerParams p;
  p.gate_chi2 = 0;
  EXPECT_THROW(Tracker{p}, std::invalid_argument);
  p = TrackerParams{};
  p.max_range_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Tracker{p}, std::invalid_argument);
  p = TrackerParams{};
  p.confirm_hits = 0;
  EXPECT_THROW(Tracker{p}, std::invalid_argument);
}

// ------------------------------------------------------ known synthetic motions

struct MotionCase {
  const char* name;
  int beams;
  Vector2d start, velocity;
  double radius;
  int scans;
  double tolerance_mps;      // |estimated - true velocity| over the last 20 scans
  double los_tolerance_mps;  // the same along the line of sight (the closing speed)
  int moving_by;             // flagged moving from this scan on
  Vector2d robot_velocity = Vector2d::Zero();
};

class NavTrackerMotion : public ::testing::TestWithParam<MotionCase> {};

TEST_P(NavTrackerMotion, EstimatesTheVelocity) {
  const MotionCase& mc = GetParam();
  World w;
  w.circles.push_back({mc.start, mc.radius, mc.velocity});
  Tracker tr(TrackerParams{});
  Ring ring;
  ring.beams = mc.beams;
  Robot robot;
  robot.velocity = mc.robot_velocity;
  double worst = 0.0, worst_los = 0.0;
  for (int k = 0; k < mc.scans; ++k) {
    run(tr, w, robot, ring, 1, k);
    // The track stands on the body's near surface.
    const Vector2d c = w.circles[0].at(k * kDt) - robot.at(k * kDt);
    const Vector2d surface = robot.at(k * kDt) + c - mc.radius * c.normalized();
    if (k >= mc.moving_by && k < mc.scans - 20) {
      const Track* trk = near(tr, surface, 0.5);
      ASSERT_NE(trk, nullptr) << "scan " << k;
      EXPECT_TRUE(trk->moving) << "scan " << k;
    }
    if (k < mc.scans - 20) continue;
    const Track* trk = near(tr, surface, 0.5);
    ASSERT_NE(trk, nullptr) << "scan " << k;
    EXPECT_EQ(trk->id, 1u) << "one track from birth to the end";
    EXPECT_TRUE(trk->confirmed && trk->moving) << "scan " << k;
    const Vector2d e = trk->velocity - mc.velocity;
    worst = std::max(worst, e.norm());
    worst_los = std::max(worst_los, std::abs(e.dot(c.normalized())));
  }
  std::printf("%s: worst velocity error over the last 20 scans %.3f m/s, along the line of sight %.3f m/s\n",
              mc.name, worst, worst_los);
  EXPECT_LT(worst, mc.tolerance_mps);
  EXPECT_LT(worst_los, mc.los_tolerance_mps);
  EXPECT_EQ(tr.tracks().size(), 1u);
}

// 16 beams are 22.5 deg apart: the range (and the closing speed) is
// measured well, the bearing only in steps of a beam, so the velocity
// across the line of sight is coarse, and a body crossing 2.5 m out is
// hidden between beams for most of each gap (then predicted at rest, see
// Track): the 16-beam crossing is 1.2 m out; 64 beams do it at 2.5 m.
INSTANTIATE_TEST_SUITE_P(
    Synthetic, NavTrackerMotion,
    ::testing::Values(
        MotionCase{"approach16", 16, Vector2d(3.5, 0.1), Vector2d(-0.5, 0.0), 0.25, 90, 0.02, 0.02, 20},
        MotionCase{"crossing16", 16, Vector2d(1.2, -1.5), Vector2d(0.0, 0.6), 0.25, 100, 0.35, 0.35, 20},
        MotionCase{"diagonal16", 16, Vector2d(3.0, -2.0), Vector2d(-0.4, 0.4), 0.25, 115, 0.3, 0.3, 60},
        MotionCase{"crossing64", 64, Vector2d(2.5, -1.5), Vector2d(0.0, 0.6), 0.25, 80, 0.15, 0.1, 25},
        MotionCase{"receding64", 64, Vector2d(1.0, 1.0), Vector2d(0.5, 0.5), 0.2, 60, 0.25, 0.05, 15},
        // The robot driving at 0.4 m/s, a body crossing its way 3 m ahead.
        MotionCase{"robot_moving64", 64, Vector2d(3.0, -2.0), Vector2d(0.0, 0.6), 0.25, 100, 0.2, 0.2, 60,
                   Vector2d(0.4, 0.0)}),
    [](const ::testing::TestParamInfo<MotionCase>& i) { return std::string(i.param.name); });

// Bodies at rest (radius 0.3, 0.15, 0.5), and the robot driving past them
// at 0.5 m/s, turning at turn_rate.
World bodies_at_rest() {
  World w;
  w.circles.push_back({Vector2d(3.0, 1.0), 0.3});
  w.circles.push_back({Vector2d(1.5, -1.2), 0.15});
  w.circles.push_back({Vector2d(4.5, -0.8), 0.5});
  return w;
}
Robot driving_past(double turn_rate) {
  Robot r;
  r.velocity = Vector2d(0.5, 0.1);
  r.turn_rate = turn_rate;
  return r;
}

// Bodies at rest (radius 0.15, 0.3, 0.5) seen by a robot that drives past
// them, straight or turning: tracks, never moving, with 16, 32 or 64 beams.
TEST(NavTracker, StaticBodiesAreNotMoving) {
  for (int beams : {16, 32, 64}) {
    for (double turn : {0.0, 0.3, -0.8}) {
      const World w = bodies_at_rest();
      const Robot r = driving_past(turn);
      Tracker tr(TrackerParams{});
      Ring ring;
      ring.beams = beams;
      int tracked = 0;
      for (int k = 0; k < 200; ++k) {
        run(tr, w, r, ring, 1, k);
        for (const Track& t : tr.tracks()) {
          EXPECT_FALSE(t.moving) << beams << " beams, turn " << turn << ", step " << k << ", track " << t.id;
          tracked += t.confirmed ? 1 : 0;
        }
      }
      EXPECT_GT(tracked, 200) << "the bodies are tracked";
    }
  }
}

// A corridor 2 m wide, walls 10 m long, the robot driving along its middle
// (and then turning): no track is ever moving, with 16 or 64 beams.
TEST(NavTracker, WallsAreNotMoving) {
  for (int beams : {16, 64}) {
    for (double turn : {0.0, 0.4}) {
      World w;
      w.walls.push_back({Vector2d(-5, 1), Vector2d(5, 1)});
      w.walls.push_back({Vector2d(-5, -1), Vector2d(5, -1)});
      w.walls.push_back({Vector2d(5, -1), Vector2d(5, 1)});
      Robot r;
      r.start = Vector2d(-3, 0.2);
      r.velocity = Vector2d(0.5, 0.0);
      r.turn_rate = turn;
      Tracker tr(TrackerParams{});
      Ring ring;
      ring.beams = beams;
      for (int k = 0; k < 200; ++k) {
        run(tr, w, r, ring, 1, k);
        for (const Track& t : tr.tracks())
          EXPECT_FALSE(t.moving) << beams << " beams, turn " << turn << ", step " << k << ", track " << t.id;
      }
    }
  }
}

// A room with pillars and two movers, the robot driving and turning: every
// track flagged moving is on a mover, never on a pillar or a wall (16 and
// 64 beams), and with 64 beams both movers are flagged within the 6 s. (16
// beams flag neither here: bodies 3-4 m out fall between beams that turn
// with the robot, and the size bound of 1.5 m is not reached.)
TEST(NavTracker, MoversAmongPillarsAndWalls) {
  for (int beams : {16, 64}) {
    World w;
    w.walls = {{Vector2d(-2, -3), Vector2d(8, -3)},
               {Vector2d(8, -3), Vector2d(8, 4)},
               {Vector2d(8, 4), Vector2d(-2, 4)},
               {Vector2d(-2, 4), Vector2d(-2, -3)}};
    w.circles = {{Vector2d(2.0, 1.5), 0.3}, {Vector2d(4.0, -1.5), 0.4}, {Vector2d(5.5, 2.0), 0.25}};
    const std::size_t pillars = w.circles.size();
    w.circles.push_back({Vector2d(3.0, -2.5), 0.25, Vector2d(0.0, 0.6)});  // crossing ahead
    w.circles.push_back({Vector2d(7.0, 0.5), 0.2, Vector2d(-0.5, 0.0)});   // coming towards the robot
    Robot r;
    r.start = Vector2d(0.0, 0.3);
    r.velocity = Vector2d(0.3, 0.0);
    r.turn_rate = 0.2;
    Tracker tr(TrackerParams{});
    Ring ring;
    ring.beams = beams;
    std::vector<bool> flagged(w.circles.size(), false);
    for (int k = 0; k < 120; ++k) {
      run(tr, w, r, ring, 1, k);
      const double t = k * kDt;
      for (const Track& trk : tr.tracks()) {
        if (!trk.moving || !trk.updated) continue;
        // The body whose surface is nearest to the track's point.
        std::size_t body = 0;
        double best = kInf;
        for (std::size_t i = 0; i < w.circles.size(); ++i) {
          const double d = std::abs((trk.position - w.circles[i].at(t)).norm() - w.circles[i].radius);
          if (d < best) {
            best = d;
            body = i;
          }
        }
        EXPECT_LT(best, 0.3) << beams << " beams, step " << k << ": a moving track off every body (a wall?)";
        EXPECT_GE(body, pillars) << beams << " beams, step " << k << ": pillar " << body << " flagged moving";
        flagged[body] = true;
      }
    }
    if (beams == 64) {
      EXPECT_TRUE(flagged[pillars]) << "the crossing mover";
      EXPECT_TRUE(flagged[pillars + 1]) << "the approaching mover";
    }
  }
}

// Two bodies on crossing courses (they meet at (3.5, 0) at t = 3.75 s and
// are one cluster for a while): afterwards each track still follows its own
// body.
TEST(NavTracker, CrossingTracksKeepTheirIds) {
  World w;
  w.circles.push_back({Vector2d(2.0, -1.5), 0.2, Vector2d(0.4, 0.4)});
  w.circles.push_back({Vector2d(2.0, 1.5), 0.2, Vector2d(0.4, -0.4)});
  Tracker tr(TrackerParams{});
  Ring ring;
  ring.beams = 64;
  run(tr, w, Robot{}, ring, 55);  // 2.75 s: both confirmed, moving
  const double t0 = 54 * kDt;
  auto surface = [&](int i, double t) {
    const Vector2d c = w.circles[static_cast<std::size_t>(i)].at(t);
    return Vector2d(c - 0.2 * c.normalized());
  };
  const Track* a = near(tr, surface(0, t0));
  const Track* b = near(tr, surface(1, t0));
  ASSERT_TRUE(a && b);
  ASSERT_NE(a->id, b->id);
  const std::uint32_t ida = a->id, idb = b->id;
  EXPECT_TRUE(a->moving && b->moving);
  run(tr, w, Robot{}, ring, 65, 55);  // to t = 6 s, well past the crossing
  const double t1 = 119 * kDt;
  const Track* a1 = tr.find(ida);
  const Track* b1 = tr.find(idb);
  ASSERT_TRUE(a1 && b1);
  EXPECT_LT((a1->position - surface(0, t1)).norm(), 0.3);
  EXPECT_LT((b1->position - surface(1, t1)).norm(), 0.3);
  EXPECT_GT(a1->velocity.y(), 0.2);
  EXPECT_LT(b1->velocity.y(), -0.2);
}

// A body crossing behind a pillar: hidden for about two seconds, its track
// coasts (not updated, predicted on) and is taken up again, same id.
TEST(NavTracker, CoastsThroughOcclusion) {
  World w;
  w.circles.push_back({Vector2d(1.6, 0.0), 0.3});                       // pillar
  w.circles.push_back({Vector2d(3.0, -2.5), 0.2, Vector2d(0.0, 0.8)});  // mover
  Tracker tr(TrackerParams{});
  Ring ring;
  ring.beams = 64;
  int hidden_steps = 0;
  std::uint32_t id = 0;
  for (int k = 0; k < 120; ++k) {
    run(tr, w, Robot{}, ring, 1, k);
    const double t = k * kDt;
    const Vector2d c = w.circles[1].at(t);
    if (k == 30) {  // y = -1.3: in sight, confirmed
      const Track* m = near(tr, c, 0.5);
      ASSERT_NE(m, nullptr);
      EXPECT_TRUE(m->confirmed);
      id = m->id;
    }
    if (k > 30 && id != 0) {
      const Track* m = tr.find(id);
      ASSERT_NE(m, nullptr) << "lost at step " << k;
      if (!m->updated) ++hidden_steps;
      EXPECT_LT((m->position - c).norm(), 0.5) << "step " << k;
    }
  }
  EXPECT_GE(hidden_steps, 8) << "the pillar hides the body";
  const Track* m = tr.find(id);
  ASSERT_NE(m, nullptr);
  EXPECT_TRUE(m->updated) << "seen again at the end";
  EXPECT_TRUE(m->moving);
  EXPECT_NEAR(m->velocity.y(), 0.8, 0.15);
}

// A track that should be seen and is not (the body vanished) is deleted
// after max_visible_misses scans; one merely out of range coasts.
TEST(NavTracker, DeletesTracksSeenToBeGone) {
  World w;
  w.circles.push_back({Vector2d(2.0, 0.0), 0.2});
  Tracker tr(TrackerParams{});
  Ring ring;
  ring.beams = 64;
  run(tr, w, Robot{}, ring, 10);
  ASSERT_EQ(tr.tracks().size(), 1u);
  w.circles.clear();
  run(tr, w, Robot{}, ring, 2, 10);
  EXPECT_EQ(tr.tracks().size(), 1u);
  run(tr, w, Robot{}, ring, 1, 12);
  EXPECT_EQ(tr.tracks().size(), 0u);
}

// ------------------------------------------------------- time to collision

// Robot at the origin at 1 m/s along +x, radius 0.5; obstacle at (5, 0)
// coming at 1 m/s: gap 4.5 closing at 2 m/s, contact at 2.25 s.
TEST(NavTrackerCollision, HeadOn) {
  RobotMotion r{0, 0, 1, 0, 0.5};
  const Threat t = assess_point(r, Vector2d(5, 0), Vector2d(-1, 0), 3.0);
  EXPECT_TRUE(t.found);
  EXPECT_DOUBLE_EQ(t.distance_m, 4.5);
  EXPECT_DOUBLE_EQ(t.time_to_collision_s, 2.25);
  EXPECT_DOUBLE_EQ(t.predicted_distance_m, 0.0);
  // Beyond a 2 s horizon: no contact; at 2 s the gap is 5 - 4 - 0.5.
  const Threat h = assess_point(r, Vector2d(5, 0), Vector2d(-1, 0), 2.0);
  EXPECT_EQ(h.time_to_collision_s, kInf);
  EXPECT_DOUBLE_EQ(h.predicted_distance_m, 0.5);
}

// Robot at rest, radius 0.5; obstacle at (5, 1) passing at 1 m/s along -x:
// closest at t = 5 s, 1 m from the centre (clearance 0.5), never touching.
// Offset 0.3 instead: it touches when 25 - 10 t + t^2 + 0.09 = 0.25, t =
// 5 - sqrt(0.16) = 4.6 s.
TEST(NavTrackerCollision, PassingAndGrazing) {
  RobotMotion r{0, 0, 0, 0, 0.5};
  const Threat t = assess_point(r, Vector2d(5, 1), Vector2d(-1, 0), 10.0);
  EXPECT_EQ(t.time_to_collision_s, kInf);
  EXPECT_NEAR(t.predicted_distance_m, 0.5, 1e-12);
  EXPECT_NEAR(t.distance_m, std::sqrt(26.0) - 0.5, 1e-12);
  const Threat g = assess_point(r, Vector2d(5, 0.3), Vector2d(-1, 0), 10.0);
  EXPECT_NEAR(g.time_to_collision_s, 4.6, 1e-12);
  EXPECT_DOUBLE_EQ(g.predicted_distance_m, 0.0);
}

// Moving apart: no contact, the predicted clearance is the present one;
// already inside: 0 at once.
TEST(NavTrackerCollision, ApartAndTouching) {
  RobotMotion r{1, 1, -0.5, 0, 0.35};
  const Threat a = assess_point(r, Vector2d(3, 1), Vector2d(0.2, 0), 3.0);
  EXPECT_EQ(a.time_to_collision_s, kInf);
  EXPECT_DOUBLE_EQ(a.predicted_distance_m, 2.0 - 0.35);
  const Threat in = assess_point(r, Vector2d(1.2, 1), Vector2d(0, 0), 3.0);
  EXPECT_EQ(in.time_to_collision_s, 0.0);
  EXPECT_EQ(in.distance_m, 0.0);
  // A static point straight ahead of a robot at 0.5 m/s: 1.65 m gap, 3.3 s.
  RobotMotion s{0, 0, 0.5, 0, 0.35};
  EXPECT_NEAR(assess_point(s, Vector2d(2, 0), Vector2d(0, 0), 5.0).time_to_collision_s, 3.3, 1e-12);
}

// The tracker's threat on a simulated scene: a robot at rest and a body
// coming straight at it at 0.5 m/s from 3.5 m (centre): its near surface
// is 3.25 - 0.5 t from the centre, so after 3 s the gap to the ring is
// 1.75 - 0.35 = 1.4 m and the contact 2.8 s away; the threat is the moving
// track, within the filter's error, and beats the static wall behind.
TEST(NavTrackerCollision, TheTrackersNearestThreat) {
  World w;
  w.circles.push_back({Vector2d(3.5, 0.0), 0.25, Vector2d(-0.5, 0.0)});
  w.walls.push_back({Vector2d(-2, -3), Vector2d(-2, 3)});
  TrackerParams p;
  p.horizon_s = 5.0;
  Tracker tr(p);
  Ring ring;
  ring.beams = 16;
  run(tr, w, Robot{}, ring, 61);  // t = 0 .. 3 s
  const RobotMotion still{0, 0, 0, 0, 0.35};
  const Threat t = tr.nearest_threat(still);
  ASSERT_TRUE(t.found);
  EXPECT_TRUE(t.moving);
  EXPECT_EQ(t.id, 1u);
  EXPECT_NEAR(t.distance_m, 1.4, 0.05);
  EXPECT_NEAR(t.time_to_collision_s, 2.8, 0.3);
  EXPECT_EQ(tr.nearest_moving(still).id, 1u);
  // The robot backing away at 0.5 m/s: closing speed 0 (no contact); the
  // nearest return of the wall behind (1.65 m gap at 0.5 m/s, 3.3 s) is
  // the threat now.
  const RobotMotion back{0, 0, -0.5, 0, 0.35};
  const Threat b = tr.nearest_threat(back);
  ASSERT_TRUE(b.found);
  EXPECT_FALSE(b.moving);
  EXPECT_EQ(b.id, 0u);
  EXPECT_NEAR(b.time_to_collision_s, 3.3, 0.01);
}

// ------------------------------------------------------------ approach cue

// A walker (r 0.25) at 1 m/s straight at a still robot, from 1.4 m of
// clearance (inside approach_range_m): the approach cue names it scans
// before the displacement test lets its track be moving, with its closing
// speed (1 m/s) and time to collision.
TEST(NavTrackerApproach, AWalkerComingAtTheRobotIsCuedBeforeItIsMoving) {
  World w;
  w.circles.push_back({Vector2d(2.0, 0.05), 0.25, Vector2d(-1.0, 0.0)});
  Tracker tr(TrackerParams{});
  Ring ring;
  const RobotMotion still{0, 0, 0, 0, 0.35};
  int cued_at = -1, moving_at = -1;
  for (int k = 0; k < 30 && moving_at < 0; ++k) {
    run(tr, w, Robot{}, ring, 1, k);
    const Threat a = tr.nearest_approaching(still);
    if (a.found && cued_at < 0) {
      cued_at = k;
      EXPECT_EQ(a.id, 1u);
      EXPECT_FALSE(a.moving);
      EXPECT_NEAR(-a.velocity.x(), 1.0, 0.35) << "its closing speed";
      // Clearance between the ring and the walker's near surface, closing at 1 m/s.
      const double gap = w.circles[0].at(k * kDt).x() - 0.25 - 0.35;
      EXPECT_NEAR(a.distance_m, gap, 0.06);
      EXPECT_NEAR(a.time_to_collision_s, gap / 1.0, 0.35);
    }
    if (tr.nearest_moving(still).found) moving_at = k;
  }
  ASSERT_GE(cued_at, 0) << "never cued";
  EXPECT_LE(cued_at, TrackerParams{}.approach_hits) << "cued at its approach_hits-th hit";
  EXPECT_TRUE(moving_at < 0 || cued_at < moving_at) << "cued at " << cued_at << ", moving at " << moving_at;
}

// Walkers going away from a still robot at 1 m/s, one from its front and
// one from its side, are never cued (a crosser is: it closes until it is
// abeam). Bodies at rest, the robot driving past them at 0.5 m/s until it
// reaches the first (138 steps): never cued with 64 beams, nor with 16 while
// it drives straight. Turning, 16 beams sweep over a body 22.5 deg apart and
// its returns slide over its surface toward the robot as well as across:
// the cue fires on some steps (measured: 19 at 0.3 rad/s, 12 at 0.8 rad/s).
// That costs caution, not safety (the guard caps the speed toward the body
// a little more); bounded here at 25 so that it does not grow unseen.
TEST(NavTrackerApproach, RecedingAndStaticBodiesAreNotCued) {
  {
    World w;
    w.circles.push_back({Vector2d(0.8, 0.8), 0.25, Vector2d(0.7, 0.7)});
    w.circles.push_back({Vector2d(0.2, -0.9), 0.25, Vector2d(0.0, -1.0)});
    Tracker tr(TrackerParams{});
    Ring ring;
    for (int k = 0; k < 40; ++k) {
      run(tr, w, Robot{}, ring, 1, k);
      const Threat a = tr.nearest_approaching(RobotMotion{0, 0, 0, 0, 0.35});
      EXPECT_FALSE(a.found) << "scan " << k << ": track " << a.id << " at (" << a.position.x() << ", "
                            << a.position.y() << ") v (" << a.velocity.x() << ", " << a.velocity.y() << ")";
    }
  }
  for (int beams : {16, 64}) {
    for (double turn : {0.0, 0.3, -0.8}) {
      const World w = bodies_at_rest();
      const Robot r = driving_past(turn);
      Tracker tr(TrackerParams{});
      Ring ring;
      ring.beams = beams;
      int cued = 0;
      for (int k = 0; k < 200; ++k) {
        run(tr, w, r, ring, 1, k);
        const Vector2d at = r.at(k * kDt);
        // Until the robot's path runs into the first body (at k = 138).
        if ((at - w.circles[0].centre).norm() < 0.3 + 0.35 + 0.1) break;
        cued += tr.nearest_approaching(RobotMotion{at.x(), at.y(), 0.5, 0.1, 0.35}).found ? 1 : 0;
      }
      std::printf("%d beams, turn %.1f rad/s: cued on %d steps\n", beams, turn, cued);
      if (beams == 64 || turn == 0.0) {
        EXPECT_EQ(cued, 0) << beams << " beams, turn " << turn;
      } else {
        EXPECT_LE(cued, 25) << beams << " beams, turn " << turn;
      }
    }
  }
}

// A body the ring has seen at rest for 1.6 s whose return then slides
// toward the robot at 0.5 m/s for 12 scans (as a door jamb's does along the
// wall's face when a 16-beam ring comes nearer: quality benchmark, `--row
// doorway --seed 13`): the filter's velocity closes, but the measured
// centroid has come 0.3 m in 2.2 s, slower than approach_mean_speed_mps
// (0.2 m/s): not cued. With the check off (0) the same track is cued — the cue as it
// was, which braked the robot short of the door. A walker coming at the
// robot from where it was first seen is still cued (the test above).
TEST(NavTrackerApproach, AReturnSlidingOnABodyLongAtRestIsNotCued) {
  for (double mean_speed : {TrackerParams{}.approach_mean_speed_mps, 0.0}) {
    TrackerParams p;
    p.approach_mean_speed_mps = mean_speed;
    Tracker tr(p);
    Ring ring;
    const RobotMotion still{0, 0, 0, 0, 0.35};
    int cued = 0;
    for (int k = 0; k < 45; ++k) {
      World w;
      const double slide = k < 33 ? 0.0 : 0.025 * (k - 32);  // 0.5 m/s toward the robot from scan 33
      w.circles.push_back({Vector2d(1.6 - slide, 0.05), 0.15});
      const Scan s = scan(w, k * kDt, Vector2d::Zero(), 0.0, ring);
      tr.update(s.view, 0, 0, 0, k * kDt);
      ASSERT_EQ(tr.tracks().size(), 1u) << "scan " << k;
      if (tr.nearest_approaching(still).found) ++cued;
    }
    std::printf("approach_mean_speed_mps %.1f: cued on %d scans\n", mean_speed, cued);
    if (mean_speed > 0.0) {
      EXPECT_EQ(cued, 0);
    } else {
      EXPECT_GT(cued, 0) << "the slide must look like closing to the filter";
    }
  }
}

// ------------------------------------------------------------- determinism

// The same inputs give bit-identical tracks, in two trackers and after reset().
TEST(NavTracker, IsDeterministic) {
  World w;
  w.circles.push_back({Vector2d(2.0, -1.5), 0.2, Vector2d(0.4, 0.4)});
  w.circles.push_back({Vector2d(2.0, 1.5), 0.2, Vector2d(0.4, -0.4)});
  w.circles.push_back({Vector2d(-1.5, 0.5), 0.3});
  w.walls.push_back({Vector2d(-3, -3), Vector2d(5, -3)});
  Robot r;
  r.velocity = Vector2d(0.2, 0.1);
  r.turn_rate = 0.2;
  Ring ring;
  ring.beams = 32;
  Tracker a(TrackerParams{}), b(TrackerParams{});
  run(a, w, r, ring, 150);
  run(b, w, r, ring, 75);
  b.reset();
  run(b, w, r, ring, 150);
  ASSERT_EQ(a.tracks().size(), b.tracks().size());
  ASSERT_GE(a.tracks().size(), 2u);
  for (std::size_t i = 0; i < a.tracks().size(); ++i) {
    const Track &x = a.tracks()[i], &y = b.tracks()[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.moving, y.moving);
    EXPECT_TRUE(x.position == y.position);
    EXPECT_TRUE(x.velocity == y.velocity);
    EXPECT_TRUE(x.covariance == y.covariance);
  }
}

}  // namespace
}  // namespace fzm::navigator
