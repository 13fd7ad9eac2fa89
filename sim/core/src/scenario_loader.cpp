// Scenario files (docs/sim.md): a world (inline or by file), the clock, the
// end conditions, start states, processes, goals and scripted events.
// Everything is checked before anything is returned.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "fzm/sim/loader.hpp"
#include "loader_map.hpp"

namespace fzm::sim {

namespace detail {
namespace {

WorldChange read_change(Map& m, const World& w) {
  int kinds = 0;
  WorldChange change;
  auto gateway = [&](const std::string& key) {
    const auto id = m.req<std::string>(key);
    if (!w.find_gateway(id)) m.fail(m.node()[key], m.field(key), "unknown gateway '" + id + "'");
    return id;
  };
  if (m.has("open_gateway")) change = OpenGateway{gateway("open_gateway")}, ++kinds;
  if (m.has("close_gateway")) {
    const auto id = gateway("close_gateway");
    if (w.find_gateway(id)->kind == GatewayKind::kOpening) {
      m.fail(m.node()["close_gateway"], m.field("close_gateway"),
             "'" + id + "' is an opening: it cannot close");
    }
    change = CloseGateway{id}, ++kinds;
  }
  if (m.has("add_obstacle")) {
    Map o(m.reader(), m.get("add_obstacle"), m.field("add_obstacle"));
    change = AddObstacle{read_world_obstacle(o)};
    o.finish();
    ++kinds;
  }
  if (m.has("move_obstacle")) {
    Map o(m.reader(), m.get("move_obstacle"), m.field("move_obstacle"));
    change = MoveObstacle{o.req<std::string>("id"), o.req<Pose2>("pose")};
    o.finish();
    ++kinds;
  }
  if (m.has("remove_obstacle")) change = RemoveObstacle{m.req<std::string>("remove_obstacle")}, ++kinds;
  if (kinds != 1) {
    m.fail(m.node(), m.path(),
           "an event has exactly one of open_gateway, close_gateway, add_obstacle, move_obstacle, "
           "remove_obstacle");
  }
  return change;
}

Scenario parse_scenario(const YAML::Node& root, const std::string& file, const std::string& base_dir) {
  Scenario sc;
  bool step_timeout_given = false;
  sc.source = file;
  const config::Reader reader(file);
  Map m(reader, root, "");
  sc.name = m.opt<std::string>("name", std::filesystem::path(file).stem().string());
  sc.description = m.opt<std::string>("description", "");
  {
    const YAML::Node wn = m.get("world");
    if (wn.IsScalar()) {
      auto p = std::filesystem::path(wn.Scalar());
      if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
      sc.world = load_world_file(p.lexically_normal().string());
    } else {
      sc.world = parse_world(wn, file, "world");
    }
  }
  if (m.has("clock")) {
    Map c(reader, m.get("clock"), "clock");
    sc.clock.dt_s = c.positive("dt_s", sc.clock.dt_s);
    if (sc.clock.dt_s > 1.0) c.fail(c.node()["dt_s"], c.field("dt_s"), "must be <= 1 s");
    if (sc.clock.dt_s < kMinStep_s)
      c.fail(c.node()["dt_s"], c.field("dt_s"), "must be >= " + Map::limit_text(kMinStep_s, "s"));
    const auto mode = c.opt<std::string>("mode", "lockstep");
    if (mode == "lockstep")
      sc.clock.mode = ClockMode::kLockstep;
    else if (mode == "realtime")
      sc.clock.mode = ClockMode::kRealtime;
    else
      c.fail(c.node()["mode"], c.field("mode"), "expected lockstep or realtime");
    step_timeout_given = c.has("step_timeout_s");
    sc.clock.step_timeout_s =
        c.positive_up_to("step_timeout_s", sc.clock.step_timeout_s, kMaxDuration_s, "s");
    sc.clock.max_consecutive_timeouts =
        c.opt<int>("max_consecutive_timeouts", sc.clock.max_consecutive_timeouts);
    if (sc.clock.max_consecutive_timeouts < 1) {
      c.fail(c.node()["max_consecutive_timeouts"], c.field("max_consecutive_timeouts"), "must be >= 1");
    }
    sc.clock.startup_timeout_s =
        c.positive_up_to("startup_timeout_s", sc.clock.startup_timeout_s, kMaxDuration_s, "s");
    sc.clock.realtime_factor = c.positive_up_to("realtime_factor", sc.clock.realtime_factor, 1000.0, "");
    c.finish();
  }
  if (m.has("end")) {
    Map e(reader, m.get("end"), "end");
    sc.end.step_limit = e.opt<std::uint64_t>("step_limit", sc.end.step_limit);
    if (sc.end.step_limit < 1) e.fail(e.node()["step_limit"], e.field("step_limit"), "must be >= 1");
    sc.end.time_limit_s = e.non_negative_up_to("time_limit_s", 0.0, kMaxDuration_s, "s");
    sc.end.end_on_collision = e.opt<bool>("end_on_collision", false);
    e.finish();
  }
  for_each_item(m, "starts", [&](Map& st) {
    // Start states that differ from the world file's.
    if (st.has("robot")) {
      const auto id = st.req<std::string>("robot");
      auto it = std::find_if(sc.world.robots.begin(), sc.world.robots.end(),
                             [&](const RobotSpec& r) { return r.id == id; });
      if (it == sc.world.robots.end())
        st.fail(st.node()["robot"], st.field("robot"), "unknown robot '" + id + "'");
      it->start = st.req<Pose2>("pose");
      if (auto why = place_problem(sc.world, it->start.position()))
        st.fail(st.node()["pose"], st.field("pose"), "the robot would start " + *why);
    } else if (st.has("arm")) {
      const auto id = st.req<std::string>("arm");
      auto it = std::find_if(sc.world.arms.begin(), sc.world.arms.end(),
                             [&](const ArmSpec& a) { return a.id == id; });
      if (it == sc.world.arms.end()) st.fail(st.node()["arm"], st.field("arm"), "unknown arm '" + id + "'");
      const auto deg = st.req<std::vector<double>>("joints_deg");
      if (deg.size() != it->links_m.size())
        st.fail(st.node()["joints_deg"], st.field("joints_deg"), "needs one angle per joint");
      for (std::size_t j = 0; j < deg.size(); ++j) {
        it->start_rad[j] = geometry::deg2rad(deg[j]);
        if (it->start_rad[j] < it->joint_min_rad[j] || it->start_rad[j] > it->joint_max_rad[j]) {
          st.fail(st.node()["joints_deg"], st.field("joints_deg"),
                  "joint " + std::to_string(j + 1) + " outside its limits");
        }
      }
    } else {
      st.fail(st.node(), st.path(), "a start names a robot (with pose) or an arm (with joints_deg)");
    }
  });
  for_each_item(m, "processes", [&](Map& p) {
    ProcessRef ref;
    ref.name = p.req<std::string>("name");
    if (ref.name.empty()) p.fail(p.node()["name"], p.field("name"), "empty process name");
    ref.args = p.opt<std::vector<std::string>>("args", {});
    sc.processes.push_back(std::move(ref));
  });
  if (m.has("lockstep")) {
    Map l(reader, m.get("lockstep"), "lockstep");
    sc.wait_robots = l.opt<std::vector<std::string>>("robots", {});
    sc.wait_arms = l.opt<std::vector<std::string>>("arms", {});
    for (const auto& id : sc.wait_robots) {
      if (!sc.world.find_robot(id))
        l.fail(l.node()["robots"], l.field("robots"), "unknown robot '" + id + "'");
    }
    for (const auto& id : sc.wait_arms) {
      if (!sc.world.find_arm(id)) l.fail(l.node()["arms"], l.field("arms"), "unknown arm '" + id + "'");
    }
    sc.wait_participants = l.opt<std::vector<std::string>>("participants", {});
    // A participant may be waiting for a peer's sample while the two are
    // still discovering each other (seconds on a loaded machine, measured:
    // a 2 s timeout hit at step 2 of exp2 under two busy loops and two
    // compilers), and a step that times out is no longer a fact.
    if (!sc.wait_participants.empty() && !step_timeout_given)
      sc.clock.step_timeout_s = kParticipantStepTimeout_s;
    for (const auto& name : sc.wait_participants) {
      // "robot/..." and "arm/..." name the commands the barrier waits for.
      if (name.empty() || name == "sim" || name.rfind("robot/", 0) == 0 || name.rfind("arm/", 0) == 0 ||
          name.size() > 64)
        l.fail(
            l.node()["participants"], l.field("participants"),
            "bad participant name '" + name + "' (1-64 characters, not \"sim\", not robot/... or arm/...)");
      if (std::count(sc.wait_participants.begin(), sc.wait_participants.end(), name) > 1)
        l.fail(l.node()["participants"], l.field("participants"), "participant '" + name + "' named twice");
    }
    l.finish();
  }
  for_each_item(m, "goals", [&](Map& g) {
    if (g.has("robot") && g.has("place")) {
      MissionGoal goal;
      goal.robot_id = g.req<std::string>("robot");
      if (!sc.world.find_robot(goal.robot_id))
        g.fail(g.node()["robot"], g.field("robot"), "unknown robot '" + goal.robot_id + "'");
      goal.place = g.req<std::string>("place");
      goal.tolerance_m = g.length("tolerance_m", goal.tolerance_m);
      sc.goals.emplace_back(goal);
    } else if (g.has("robot")) {
      RobotGoal goal;
      goal.robot_id = g.req<std::string>("robot");
      if (!sc.world.find_robot(goal.robot_id))
        g.fail(g.node()["robot"], g.field("robot"), "unknown robot '" + goal.robot_id + "'");
      goal.position = g.req<Vec2>("position");
      if (auto why = place_problem(sc.world, goal.position))
        g.fail(g.node()["position"], g.field("position"), "the goal is " + *why);
      goal.tolerance_m = g.length("tolerance_m", goal.tolerance_m);
      goal.max_speed_mps = g.positive_up_to("max_speed_mps", goal.max_speed_mps, kMaxSpeed_mps, "m/s");
      goal.stop_at_goal = g.opt<bool>("stop_at_goal", true);
      sc.goals.emplace_back(goal);
    } else if (g.has("arm")) {
      ArmGoal goal;
      goal.arm_id = g.req<std::string>("arm");
      const ArmSpec* arm = sc.world.find_arm(goal.arm_id);
      if (!arm) g.fail(g.node()["arm"], g.field("arm"), "unknown arm '" + goal.arm_id + "'");
      const auto deg = g.req<std::vector<double>>("joints_deg");
      if (deg.size() != arm->links_m.size()) {
        g.fail(g.node()["joints_deg"], g.field("joints_deg"),
               "needs one angle per joint (" + std::to_string(arm->links_m.size()) + ")");
      }
      for (std::size_t j = 0; j < deg.size(); ++j) {
        const double r = geometry::deg2rad(deg[j]);
        if (r < arm->joint_min_rad[j] || r > arm->joint_max_rad[j]) {
          g.fail(g.node()["joints_deg"], g.field("joints_deg"),
                 "joint " + std::to_string(j + 1) + " outside its limits");
        }
        goal.joints_rad.push_back(r);
      }
      goal.tolerance_rad = geometry::deg2rad(
          g.positive_up_to("tolerance_deg", geometry::rad2deg(goal.tolerance_rad), 360.0, "deg"));
      sc.goals.emplace_back(goal);
    } else {
      g.fail(g.node(), g.path(), "a goal names a robot (with position or place) or an arm");
    }
  });
  for_each_item(m, "events", [&](Map& e) {
    ScriptedChange ev;
    const bool by_step = e.has("at_step"), by_time = e.has("at_s");
    if (by_step == by_time) e.fail(e.node(), e.path(), "an event has exactly one of at_step, at_s");
    ev.at_step = by_step ? e.req<std::uint64_t>("at_step")
                         : static_cast<std::uint64_t>(std::llround(
                               e.non_negative_up_to("at_s", 0.0, kMaxDuration_s, "s") / sc.clock.dt_s));
    ev.change = read_change(e, sc.world);
    sc.events.push_back(std::move(ev));
  });
  std::stable_sort(sc.events.begin(), sc.events.end(),
                   [](const ScriptedChange& a, const ScriptedChange& b) { return a.at_step < b.at_step; });
  m.finish();
  return sc;
}

}  // namespace
}  // namespace detail

Scenario load_scenario_text(const std::string& text, const std::string& name, const std::string& base_dir) {
  return detail::as_load_error([&] {
    const YAML::Node root = config::parse(text, name, "YAML syntax: ");
    if (!root.IsMap()) throw LoadError(name, 0, "", "expected a mapping at the top level");
    return detail::parse_scenario(root, name, base_dir);
  });
}

Scenario load_scenario_file(const std::string& path) {
  const auto base = std::filesystem::path(path).parent_path().string();
  return load_scenario_text(detail::as_load_error([&] { return config::read_text(path); }), path,
                            base.empty() ? "." : base);
}

}  // namespace fzm::sim
