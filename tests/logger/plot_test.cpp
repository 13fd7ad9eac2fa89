// `fzm plot`'s record-to-figure extraction and drawing without DDS: a
// recording is written with the store (samples serialized by the generated
// types, as a DDS writer would), then read back, filtered and drawn.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <gtest/gtest.h>

#include "../figures/png.hpp"
#include "fzm/logger/contracts.hpp"
#include "fzm/logger/idl.hpp"
#include "fzm/logger/plot.hpp"
#include "fzm/logger/store.hpp"
#include "fzm/msg/arm.h"
#include "fzm/msg/description.h"
#include "fzm/msg/mission.h"
#include "fzm/msg/mobile.h"
#include "fzm/msg/sim.h"

namespace {

using namespace fzm::logger;
namespace fs = std::filesystem;
namespace msg = fzm::msg;
using fzm::figures::testing::Png;

template <class T>
std::vector<std::uint8_t> cdr(const T& value) {
  std::vector<char> buffer(1 << 16);
  eprosima::fastcdr::FastBuffer fb(buffer.data(), buffer.size());
  eprosima::fastcdr::Cdr c(fb, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  c.serialize_encapsulation();
  value.serialize(c);
  return {buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(c.getSerializedDataLength())};
}

constexpr std::int64_t kStepNs = 50'000'000;  // 0.05 s

msg::Obstacle box(const std::string& id, double x, double y, double sx, double sy, bool moving = false) {
  msg::Obstacle o;
  o.id(id);
  o.shape(msg::SHAPE_BOX);
  o.pose().x_m(x);
  o.pose().y_m(y);
  o.size_x_m(sx);
  o.size_y_m(sy);
  o.height_m(1);
  o.moving(moving);
  return o;
}

// A 10 x 6 m hall with a box; a moving box walking up x = 8; robot r1
// along y = 1 from x = 1 (one state per step), robot r2 standing at (2, 5);
// a goal for r1, a two-sector map and a plan; arm "adept" swinging.
class Recording {
 public:
  explicit Recording(const std::string& name) {
    dir_ = fs::temp_directory_path() / ("fzm-plot-" + std::to_string(::getpid()) + "-" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / "run.db").string();
  }
  ~Recording() { fs::remove_all(dir_); }
  Recording(const Recording&) = delete;
  Recording& operator=(const Recording&) = delete;

  const std::string& path() const { return path_; }
  fs::path dir() const { return dir_; }

  // A topic with this build's IDL (or `idl_text` instead).
  std::uint32_t topic(const std::string& name, const std::string& type, const std::string& file,
                      const std::string& idl_text = {}) {
    TopicInfo t;
    t.name = name;
    t.type_name = type;
    t.idl_file = file;
    t.qos = "reliable, volatile, keep-last 1";
    topics_.push_back(t);
    bool have = false;
    for (const auto& ty : types_) have = have || ty.name == type;
    if (!have)
      types_.push_back(
          {type, file, idl_text.empty() ? self_contained_idl(contract_files(), file) : idl_text});
    return static_cast<std::uint32_t>(topics_.size() - 1);
  }

  template <class T>
  void add(std::uint32_t topic, const T& value) {
    Sample s;
    s.topic = topic;
    s.log_time_ns = ++clock_;
    s.source_time_ns = clock_;
    s.sequence_number = static_cast<std::uint64_t>(clock_);
    s.data = cdr(value);
    samples_.push_back(std::move(s));
  }

  void write() {
    StoreOptions o;
    o.path = path_;
    o.label = "unit hall";
    StoreWriter w(o, topics_, types_);
    for (auto& s : samples_) w.push(std::move(s));
    w.close();
  }

  // The standard scene.
  // `described`: with fzm/sim/robot_description samples for r1 (0.25 m) and
  // the arm (base (5, 3), links 0.4, 0.3, 0.2), as fzm-sim sends them.
  void hall(bool with_arm = false, bool described = false) {
    const auto world = topic("fzm/sim/world", "fzm::msg::WorldObstacles", "sim");
    const auto state = topic("fzm/mobile/state", "fzm::msg::MobileState", "mobile");
    const auto goal = topic("fzm/nav/local_goal", "fzm::msg::LocalGoal", "mobile");
    const auto map = topic("fzm/map/topological", "fzm::msg::TopologicalMap", "mission");
    const auto plan = topic("fzm/mission/plan", "fzm::msg::Plan", "mission");
    const auto collision = topic("fzm/sim/collision", "fzm::msg::CollisionEvent", "sim");
    const auto clock = topic("fzm/sim/clock", "fzm::msg::Clock", "sim");
    std::uint32_t arm = 0;
    if (with_arm) arm = topic("fzm/arm/state", "fzm::msg::ArmState", "arm");
    if (described) {
      const auto description =
          topic("fzm/sim/robot_description", "fzm::msg::RobotDescription", "description");
      msg::RobotDescription d;
      d.kind(msg::ROBOT_MOBILE);
      d.id("r1");
      d.mobile().footprint_radius_m(0.25);
      add(description, d);
      msg::RobotDescription a;
      a.kind(msg::ROBOT_ARM);
      a.id("adept");
      a.arm().base().x_m(5);
      a.arm().base().y_m(3);
      a.arm().link_length_m({0.4, 0.3, 0.2});
      a.arm().link_radius_m(0.03);
      add(description, a);
    }

    msg::TopologicalMap m;
    m.name("hall");
    m.revision(1);
    for (const auto& [id, x0] : {std::pair{"R1", 0.0}, {"R2", 5.0}}) {
      msg::MapSector s;
      s.id(id);
      s.frame().x_m(x0);  // each sector's frame at its lower left corner
      for (const auto& [x, y] : {std::pair{0.0, 0.0}, {5.0, 0.0}, {5.0, 6.0}, {0.0, 6.0}}) {
        msg::Point2D p;
        p.x_m(x);
        p.y_m(y);
        s.outline().push_back(p);
      }
      m.sectors().push_back(s);
    }
    add(map, m);
    msg::Plan p;
    p.robot_id("r1");
    p.revision(1);
    for (const auto& [sector, x] : {std::pair{"R1", 4.0}, {"R2", 4.0}, {"NOWHERE", 1.0}}) {
      msg::PlanStep step;
      step.sector(sector);
      step.target().x_m(x);  // R1 (4, 1) and R2 (4, 1) = world (9, 1)
      step.target().y_m(1.0);
      p.steps().push_back(step);
    }
    add(plan, p);
    msg::LocalGoal g;
    g.robot_id("r1");
    g.position().x_m(9);
    g.position().y_m(1);
    g.tolerance_m(0.3);
    g.active(true);
    add(goal, g);
    for (std::uint64_t k = 0; k <= 80; ++k) {
      const auto t = static_cast<std::int64_t>(k) * kStepNs;
      msg::Clock c;
      c.step(k);
      c.sim_time_ns(t);
      add(clock, c);
      msg::WorldObstacles w;
      w.step(k);
      w.stamp_ns(t);
      w.obstacles().push_back(box("wall/south", 5, 0, 10, 0.1));
      w.obstacles().push_back(box("wall/north", 5, 6, 10, 0.1));
      w.obstacles().push_back(box("obstacle/box", 5, 4, 1, 1));
      w.obstacles().push_back(box("obstacle/walker", 8, 2 + 0.04 * static_cast<double>(k), 0.4, 0.4, true));
      add(world, w);
      msg::MobileState s;
      s.robot_id("r1");
      s.step(k);
      s.stamp_ns(t);
      s.pose().x_m(1 + 0.1 * static_cast<double>(k));
      s.pose().y_m(1);
      s.speed_mps(static_cast<double>(k) / 80.0);
      add(state, s);
      s.robot_id("r2");
      s.pose().x_m(2);
      s.pose().y_m(5);
      s.speed_mps(0);
      add(state, s);
      if (with_arm) {
        msg::ArmState a;
        a.arm_id("adept");
        a.step(k);
        a.stamp_ns(t);
        a.joint_position_rad({0.01 * static_cast<double>(k), 0.0, 0.0});
        add(arm, a);
      }
    }
    msg::CollisionEvent e;
    e.step(40);
    e.stamp_ns(40 * kStepNs);
    e.body_a("robot/r1");
    e.body_b("obstacle/box");
    e.position().x_m(5);
    e.position().y_m(1);
    add(collision, e);
    write();
  }

 private:
  fs::path dir_;
  std::string path_;
  std::vector<TopicInfo> topics_;
  std::vector<TypeInfo> types_;
  std::vector<Sample> samples_;
  std::int64_t clock_ = 1000;
};

const fzm::figures::RobotPath* robot(const RecordedRun& run, const std::string& id) {
  for (const auto& r : run.mobile.robots)
    if (r.id == id) return &r;
  return nullptr;
}

TEST(LoggerPlot, ExtractsWorldPathsGoalMapAndPlan) {
  Recording rec("extract");
  rec.hall();
  LogFile log(rec.path());
  PlotOptions o;
  o.robot_radius_m["r1"] = 0.3;
  const RecordedRun run = extract(log, o);
  EXPECT_TRUE(run.warnings.empty());
  EXPECT_EQ(run.mobile.title, "unit hall");  // the recording's label
  ASSERT_EQ(run.mobile.bodies.size(), 3U);   // the moving box is a trace, not a body
  ASSERT_EQ(run.mobile.moving.size(), 1U);
  EXPECT_EQ(run.mobile.moving[0].footprints.size(), 81U);
  EXPECT_NEAR(run.mobile.moving[0].footprints.back().centre.y, 2 + 0.04 * 80, 1e-9);
  const auto* r1 = robot(run, "r1");
  ASSERT_NE(r1, nullptr);
  ASSERT_EQ(r1->samples.size(), 81U);
  EXPECT_DOUBLE_EQ(r1->samples.front().position.x, 1.0);
  EXPECT_DOUBLE_EQ(r1->samples.back().position.x, 9.0);
  EXPECT_DOUBLE_EQ(r1->samples.back().speed_mps, 1.0);
  EXPECT_DOUBLE_EQ(r1->radius_m, 0.3);
  ASSERT_TRUE(r1->goal.has_value());
  EXPECT_DOUBLE_EQ(r1->goal->x, 9.0);
  EXPECT_DOUBLE_EQ(r1->goal_tolerance_m, 0.3);
  const auto* r2 = robot(run, "r2");
  ASSERT_NE(r2, nullptr);
  EXPECT_DOUBLE_EQ(r2->radius_m, 0.35);  // no scenario radius: the default
  EXPECT_FALSE(r2->goal.has_value());
  EXPECT_EQ(run.mobile_states, 162U);
  EXPECT_EQ(run.first_step, 0U);
  EXPECT_EQ(run.last_step, 80U);
  EXPECT_DOUBLE_EQ(run.last_s, 4.0);
  // Sectors placed by their frames; plan targets likewise, an unknown sector's left out.
  ASSERT_EQ(run.mobile.sectors.size(), 2U);
  EXPECT_DOUBLE_EQ(run.mobile.sectors[1].outline[1].x, 10.0);
  ASSERT_EQ(run.mobile.routes.size(), 1U);
  ASSERT_EQ(run.mobile.routes[0].targets.size(), 2U);
  EXPECT_DOUBLE_EQ(run.mobile.routes[0].targets[0].x, 4.0);
  EXPECT_DOUBLE_EQ(run.mobile.routes[0].targets[1].x, 9.0);
  ASSERT_EQ(run.mobile.collisions.size(), 1U);
  EXPECT_NE(run.mobile.caption.find("r1 path 8.00 m"), std::string::npos) << run.mobile.caption;
  EXPECT_NE(run.mobile.caption.find("steps 0-80"), std::string::npos) << run.mobile.caption;
}

TEST(LoggerPlot, RobotAndWindowSelectWhatIsDrawn) {
  Recording rec("filter");
  rec.hall();
  LogFile log(rec.path());
  PlotOptions o;
  o.robot = "r1";
  o.from_s = 1.0;  // steps 20..
  o.to_s = 2.0;    // ..40
  const RecordedRun run = extract(log, o);
  ASSERT_EQ(run.mobile.robots.size(), 1U);
  const auto& r1 = run.mobile.robots[0];
  EXPECT_EQ(r1.id, "r1");
  ASSERT_EQ(r1.samples.size(), 21U);
  EXPECT_EQ(r1.samples.front().step, 20U);
  EXPECT_EQ(r1.samples.back().step, 40U);
  // Static geometry stays (it was published before the window too); moving traces are windowed.
  EXPECT_EQ(run.mobile.bodies.size(), 3U);
  ASSERT_EQ(run.mobile.moving.size(), 1U);
  EXPECT_EQ(run.mobile.moving[0].steps.front(), 20U);
  EXPECT_EQ(run.mobile.moving[0].steps.back(), 40U);
  EXPECT_EQ(run.mobile.collisions.size(), 1U);  // step 40 is inside

  o.robot = "r2";
  o.to_s.reset();
  const RecordedRun other = extract(log, o);
  ASSERT_EQ(other.mobile.robots.size(), 1U);
  EXPECT_EQ(other.mobile.robots[0].id, "r2");
  EXPECT_TRUE(other.mobile.routes.empty());  // r1's plan
  EXPECT_TRUE(other.mobile.collisions.empty());

  o.robot = "nobody";
  try {
    extract(log, o);
    FAIL() << "an unknown robot was accepted";
  } catch (const PlotError& e) {
    EXPECT_NE(std::string(e.what()).find("--robot nobody: not in"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("robots: r1, r2"), std::string::npos) << e.what();
  }
  o.robot.clear();
  o.from_s = 3.0;
  o.to_s = 2.0;
  EXPECT_THROW(extract(log, o), PlotError);
}

TEST(LoggerPlot, DrawsThePngAtTheRequestedSizeWithTheSceneWhereItIs) {
  Recording rec("draw");
  rec.hall();
  LogFile log(rec.path());
  PlotOptions o;
  o.output = rec.dir() / "hall.png";
  o.width_px = 700;
  o.robot = "r1";
  std::ostringstream warn;
  const auto files = plot(log, o, warn);
  ASSERT_EQ(files, std::vector<fs::path>{o.output});
  const Png png(o.output);
  ASSERT_EQ(png.width(), 700);
  ASSERT_EQ(png.height(), 560);  // 4/5 of the width
  fzm::figures::MobileOptions mo;
  mo.width_px = 700;
  mo.height_px = 560;
  const auto view = fzm::figures::viewport(extract(log, o).mobile, mo);
  const auto wall = view.to_pixel({5, 0});
  EXPECT_TRUE(png.at(wall.x, wall.y).grey()) << "south wall";
  const auto box = view.to_pixel({5, 4});
  EXPECT_TRUE(png.at(box.x, box.y).grey()) << "box";
  const auto start = view.to_pixel({1, 1});
  const auto s = png.at(start.x, start.y);
  EXPECT_TRUE(s.g > s.r && s.g > s.b) << "start marker green";
  const auto end = view.to_pixel({8.9, 1});  // just short of the goal cross
  const auto e = png.at(end.x, end.y);
  EXPECT_TRUE(e.coloured() && e.r > e.b) << "the fast end of the path is red";
  const auto sector = view.to_pixel({2.5, 4.5});  // inside R1, away from everything
  const auto c = png.at(sector.x, sector.y);
  EXPECT_TRUE(c.b > c.r && !c.white()) << "sector fill";
}

TEST(LoggerPlot, WritesSvgAndPdfAndRefusesOtherNames) {
  Recording rec("formats");
  rec.hall();
  LogFile log(rec.path());
  PlotOptions o;
  std::ostringstream warn;
  for (const char* name : {"hall.svg", "hall.pdf"}) {
    o.output = rec.dir() / name;
    plot(log, o, warn);
    std::ifstream in(o.output, std::ios::binary);
    std::string head(5, '\0');
    in.read(head.data(), 5);
    EXPECT_TRUE(head == "<?xml" || head == "%PDF-") << name << ": " << head;
  }
  o.output = rec.dir() / "hall.jpg";
  EXPECT_THROW(plot(log, o, warn), PlotError);
  o.output = rec.dir() / "hall.png";
  o.width_px = 50;
  EXPECT_THROW(plot(log, o, warn), PlotError);
}

TEST(LoggerPlot, NothingDrawableIsAnErrorNamingTheFile) {
  Recording rec("empty");
  const auto clock = rec.topic("fzm/sim/clock", "fzm::msg::Clock", "sim");
  msg::Clock c;
  rec.add(clock, c);
  rec.write();
  LogFile log(rec.path());
  PlotOptions o;
  o.output = rec.dir() / "x.png";
  std::ostringstream warn;
  try {
    plot(log, o, warn);
    FAIL() << "drew a recording without states";
  } catch (const PlotError& e) {
    EXPECT_NE(std::string(e.what()).find(rec.path() + ": nothing to draw"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(o.output));
}

TEST(LoggerPlot, ARecordedTypeWithAnotherLayoutIsLeftOutWithAWarning) {
  Recording rec("layout");
  // MobileState as an older contract might have had it: no speed member.
  const std::string old_idl =
      "module fzm { module msg { struct Pose2D { double x_m; double y_m; double theta_rad; };\n"
      "struct MobileState { @key string<64> robot_id; unsigned long long step; long long stamp_ns;\n"
      "Pose2D pose; }; }; };\n";
  const auto state = rec.topic("fzm/mobile/state", "fzm::msg::MobileState", "mobile", old_idl);
  msg::MobileState s;
  s.robot_id("r1");
  rec.add(state, s);
  rec.write();
  LogFile log(rec.path());
  PlotOptions o;
  const RecordedRun run = extract(log, o);
  ASSERT_EQ(run.warnings.size(), 1U);
  EXPECT_NE(run.warnings[0].find("fzm/mobile/state: recorded as fzm::msg::MobileState with another layout"),
            std::string::npos)
      << run.warnings[0];
  EXPECT_TRUE(run.mobile.robots.empty());
}

TEST(LoggerPlot, AnArmNeedsItsGeometryAndGoesBesideTheMobileFigure) {
  Recording rec("arm");
  rec.hall(true);
  LogFile log(rec.path());
  PlotOptions o;
  o.output = rec.dir() / "run.png";
  o.robot = "adept";
  std::ostringstream warn;
  try {
    plot(log, o, warn);
    FAIL() << "an arm without geometry was drawn";
  } catch (const PlotError& e) {
    EXPECT_NE(std::string(e.what()).find("fzm/sim/robot_description"), std::string::npos) << e.what();
  }
  o.arm_geometry["adept"] = {{5, 3}, 0.0, {0.4, 0.3, 0.2}, 0.03};
  EXPECT_EQ(plot(log, o, warn), std::vector<fs::path>{o.output});  // the arm alone: to -o
  EXPECT_EQ(Png(o.output).width(), 1000);
  o.robot.clear();
  const auto both = plot(log, o, warn);
  EXPECT_EQ(both, (std::vector<fs::path>{o.output, rec.dir() / "run_adept.png"}));
  EXPECT_TRUE(fs::exists(rec.dir() / "run_adept.png"));
  o.output = rec.dir() / "run.svg";
  EXPECT_THROW(plot(log, o, warn), PlotError);  // the arm figure is PNG only
}

// What the scenario file used to supply is on the contract now: the
// recording's robot descriptions give the radii and the arm's geometry.
TEST(LoggerPlot, RadiiAndArmGeometryComeFromTheRecordedRobotDescription) {
  Recording rec("described");
  rec.hall(true, true);
  LogFile log(rec.path());
  PlotOptions o;
  RecordedRun run = extract(log, o);
  ASSERT_NE(robot(run, "r1"), nullptr);
  EXPECT_DOUBLE_EQ(robot(run, "r1")->radius_m, 0.25);
  EXPECT_DOUBLE_EQ(robot(run, "r2")->radius_m, 0.35);  // not described: the default
  ASSERT_EQ(run.arms.count("adept"), 1U);
  EXPECT_EQ(run.arms.at("adept").arm.links_m, (std::vector<double>{0.4, 0.3, 0.2}));
  EXPECT_DOUBLE_EQ(run.arms.at("adept").arm.base.x, 5.0);
  EXPECT_DOUBLE_EQ(run.arms.at("adept").arm.link_radius_m, 0.03);
  o.robot_radius_m["r1"] = 0.3;  // an explicit radius wins
  run = extract(log, o);
  EXPECT_DOUBLE_EQ(robot(run, "r1")->radius_m, 0.3);

  o.output = rec.dir() / "run.png";
  std::ostringstream warn;
  EXPECT_EQ(plot(log, o, warn), (std::vector<fs::path>{o.output, rec.dir() / "run_adept.png"}));
  EXPECT_TRUE(warn.str().empty()) << warn.str();
}

// One naming rule for `fzm plot -o F` and `fzm run --figure F`.
TEST(LoggerPlot, FigureFilesAreNamedByOneRule) {
  const fs::path f = "/tmp/f.png";
  RecordedRun run;
  run.arms["a"].arm.links_m = {0.5};
  EXPECT_EQ(figure_files(run, f), std::vector<fs::path>{f});  // one arm alone: F
  run.arms["b"].arm.links_m = {0.5};
  EXPECT_EQ(figure_files(run, f), (std::vector<fs::path>{"/tmp/f_a.png", "/tmp/f_b.png"}));
  run.arms["c"];  // no geometry: not drawn
  EXPECT_EQ(figure_files(run, f), (std::vector<fs::path>{"/tmp/f_a.png", "/tmp/f_b.png"}));
  run.arms.erase("b");
  run.mobile.robots.push_back({});
  EXPECT_EQ(figure_files(run, f), (std::vector<fs::path>{f, "/tmp/f_a.png"}));  // beside a mobile figure
}

}  // namespace
