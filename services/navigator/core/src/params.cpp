// The parameter file (config/navigator.yaml). Every error names the file,
// the line and the field; unknown keys are errors, so a misspelt field is
// not silently ignored.
#include "fzm/navigator/params.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>

#include "fzm/navigator/conventions.hpp"

namespace fzm::navigator {

namespace {

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& field, const std::string& problem) const {
    const YAML::Mark m = node.Mark();
    throw ParamError(file_, m.is_null() ? 0 : m.line + 1, field, problem);
  }

  void allow(const YAML::Node& map, const std::string& prefix,
             std::initializer_list<const char*> keys) const {
    if (!map.IsMap()) fail(map, prefix, "expected a mapping");
    std::set<std::string> seen;
    for (const auto& kv : map) {
      const std::string key = kv.first.Scalar();
      // yaml-cpp keeps one of two equal keys silently; a repeated field is
      // almost always an editing mistake.
      if (!seen.insert(key).second) fail(kv.first, join(prefix, key), "duplicate key");
      bool ok = false;
      for (const char* k : keys) ok = ok || key == k;
      if (!ok) fail(kv.first, join(prefix, key), "unknown key");
    }
  }

  static std::string join(const std::string& prefix, const std::string& key) {
    return prefix.empty() ? key : prefix + "." + key;
  }

  std::string text(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(n, field, "expected a string");
    return n.Scalar();
  }

  double number(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(n, field, "expected a number");
    const std::string& s = n.Scalar();
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(v)) fail(n, field, "'" + s + "' is not a finite number");
    return v;
  }

  bool boolean(const YAML::Node& n, const std::string& field) const {
    const std::string s = text(n, field);
    if (s == "true" || s == "on" || s == "yes") return true;
    if (s == "false" || s == "off" || s == "no") return false;
    fail(n, field, "expected true or false");
  }

  AngleUnit unit(const YAML::Node& n, const std::string& field) const {
    const std::string s = text(n, field);
    if (s == "deg" || s == "degrees") return AngleUnit::kDegrees;
    if (s == "rad" || s == "radians") return AngleUnit::kRadians;
    fail(n, field, "expected deg or rad");
  }

  // Reads map[key] into `out` when present.
  void get(const YAML::Node& map, const std::string& prefix, const char* key, double& out) const {
    if (const YAML::Node n = map[key]) out = number(n, join(prefix, key));
  }
  void get(const YAML::Node& map, const std::string& prefix, const char* key, std::string& out) const {
    if (const YAML::Node n = map[key]) out = text(n, join(prefix, key));
  }
  void get(const YAML::Node& map, const std::string& prefix, const char* key, bool& out) const {
    if (const YAML::Node n = map[key]) out = boolean(n, join(prefix, key));
  }
  void get_deg(const YAML::Node& map, const std::string& prefix, const char* key, double& out_rad) const {
    if (const YAML::Node n = map[key]) out_rad = geometry::deg2rad(number(n, join(prefix, key)));
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

std::filesystem::path resolve(const std::filesystem::path& base, const std::string& p) {
  std::filesystem::path path(p);
  if (path.is_relative()) path = base / path;
  return path.lexically_normal();
}

// Line of a top-level key, for errors found after parsing.
int line_of(const YAML::Node& root, const char* key) {
  if (!root.IsMap()) return 0;
  const YAML::Node n = root[key];
  if (!n || n.Mark().is_null()) return 0;
  return n.Mark().line + 1;
}

}  // namespace

std::string_view to_string(SpeedMode mode) noexcept {
  return mode == SpeedMode::kFuzzy ? "steering_velocity" : "steering_only";
}

std::optional<SpeedMode> parse_speed_mode(std::string_view text) noexcept {
  if (text == "steering_velocity" || text == "fuzzy") return SpeedMode::kFuzzy;
  if (text == "steering_only" || text == "constant") return SpeedMode::kConstant;
  return std::nullopt;
}

NavigatorParams parse_params(std::string_view text, const std::string& name,
                             const std::filesystem::path& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw ParamError(name, e.mark.is_null() ? 0 : e.mark.line + 1, "", e.msg);
  }
  const Reader r(name);
  NavigatorParams p;
  p.source = name;
  if (!root.IsMap()) throw ParamError(name, 0, "", "expected a mapping at the top level");
  r.allow(root, "",
          {"steering",
           "velocity",
           "behaviors",
           "speed_mode",
           "constant_speed_mps",
           "scan_radius_m",
           "footprint_radius_m",
           "distance_offset_m",
           "no_obstacle",
           "arrival_tolerance_m",
           "default_max_speed_mps",
           "creep_speed_mps",
           "creep_clearance_m",
           "max_delta_heading_deg",
           "max_delta_speed_mps",
           "default_dt_s",
           "input_deadline_s",
           "command_valid_for_s",
           "commit",
           "stuck",
           "escape"});

  if (const YAML::Node s = root["steering"]) {
    r.allow(s, "steering", {"file", "inputs", "output", "angle_unit"});
    if (const YAML::Node f = s["file"]) p.steering.file = resolve(base_dir, r.text(f, "steering.file"));
    if (const YAML::Node in = s["inputs"]) {
      r.allow(in, "steering.inputs", {"distance", "goal_angle", "obstacle_angle"});
      r.get(in, "steering.inputs", "distance", p.steering.distance_input);
      r.get(in, "steering.inputs", "goal_angle", p.steering.goal_angle_input);
      r.get(in, "steering.inputs", "obstacle_angle", p.steering.obstacle_angle_input);
    }
    r.get(s, "steering", "output", p.steering.output);
    if (const YAML::Node u = s["angle_unit"]) p.steering.angle_unit = r.unit(u, "steering.angle_unit");
  }
  if (p.steering.file.empty()) throw ParamError(name, 0, "steering.file", "missing");

  if (const YAML::Node v = root["velocity"]) {
    r.allow(v, "velocity",
            {"file", "inputs", "output", "output_unit", "output_scale", "obstacle_sector_deg"});
    if (const YAML::Node f = v["file"]) p.velocity.file = resolve(base_dir, r.text(f, "velocity.file"));
    if (const YAML::Node in = v["inputs"]) {
      r.allow(in, "velocity.inputs", {"distance", "goal_distance"});
      r.get(in, "velocity.inputs", "distance", p.velocity.distance_input);
      r.get(in, "velocity.inputs", "goal_distance", p.velocity.goal_distance_input);
    }
    r.get(v, "velocity", "output", p.velocity.output);
    if (const YAML::Node u = v["output_unit"]) {
      const std::string s = r.text(u, "velocity.output_unit");
      if (s == "per_second") {
        p.velocity.output_unit = SpeedChangeUnit::kPerSecond;
      } else if (s == "per_step") {
        p.velocity.output_unit = SpeedChangeUnit::kPerStep;
      } else {
        r.fail(u, "velocity.output_unit", "expected per_second (m/s^2) or per_step (m/s)");
      }
    }
    r.get(v, "velocity", "output_scale", p.velocity.output_scale);
    r.get(v, "velocity", "obstacle_sector_deg", p.velocity.obstacle_sector_deg);
  }
  if (p.velocity.file.empty()) throw ParamError(name, 0, "velocity.file", "missing");

  if (const YAML::Node b = root["behaviors"]) {
    r.allow(b, "behaviors", {"seek", "escape"});
    r.get(b, "behaviors", "seek", p.seek_behavior);
    r.get(b, "behaviors", "escape", p.escape.behavior);
  }
  if (const YAML::Node m = root["speed_mode"]) {
    const auto mode = parse_speed_mode(r.text(m, "speed_mode"));
    if (!mode) r.fail(m, "speed_mode", "expected steering_velocity or steering_only");
    p.speed_mode = *mode;
  }
  r.get(root, "", "constant_speed_mps", p.constant_speed_mps);
  r.get(root, "", "scan_radius_m", p.scan_radius_m);
  r.get(root, "", "footprint_radius_m", p.footprint_radius_m);
  r.get(root, "", "distance_offset_m", p.distance_offset_m);
  if (const YAML::Node n = root["no_obstacle"]) {
    r.allow(n, "no_obstacle", {"distance_m", "angle_deg"});
    if (const YAML::Node d = n["distance_m"]) {
      if (!(d.IsScalar() && d.Scalar() == "auto"))
        p.no_obstacle_distance_m = r.number(d, "no_obstacle.distance_m");
    }
    r.get_deg(n, "no_obstacle", "angle_deg", p.no_obstacle_angle_rad);
  }
  r.get(root, "", "arrival_tolerance_m", p.arrival_tolerance_m);
  r.get(root, "", "default_max_speed_mps", p.default_max_speed_mps);
  r.get(root, "", "creep_speed_mps", p.creep_speed_mps);
  r.get(root, "", "creep_clearance_m", p.creep_clearance_m);
  r.get_deg(root, "", "max_delta_heading_deg", p.max_delta_heading_rad);
  r.get(root, "", "max_delta_speed_mps", p.max_delta_speed_mps);
  r.get(root, "", "default_dt_s", p.default_dt_s);
  r.get(root, "", "input_deadline_s", p.input_deadline_s);
  r.get(root, "", "command_valid_for_s", p.command_valid_for_s);
  if (const YAML::Node c = root["commit"]) {
    r.allow(c, "commit", {"enabled", "distance_m", "sector_deg", "min_turn_deg", "halted_speed_mps"});
    r.get(c, "commit", "enabled", p.commit.enabled);
    r.get(c, "commit", "distance_m", p.commit.distance_m);
    r.get_deg(c, "commit", "sector_deg", p.commit.sector_rad);
    r.get_deg(c, "commit", "min_turn_deg", p.commit.min_turn_rad);
    r.get(c, "commit", "halted_speed_mps", p.commit.halted_speed_mps);
  }
  if (const YAML::Node s = root["stuck"]) {
    r.allow(s, "stuck", {"window_s", "min_progress_m", "halted_s", "halted_speed_mps"});
    r.get(s, "stuck", "window_s", p.stuck.window_s);
    r.get(s, "stuck", "min_progress_m", p.stuck.min_progress_m);
    r.get(s, "stuck", "halted_s", p.stuck.halted_s);
    r.get(s, "stuck", "halted_speed_mps", p.stuck.halted_speed_mps);
  }
  if (const YAML::Node e = root["escape"]) {
    r.allow(e, "escape",
            {"enabled", "side", "pass_clearance_m", "wall_distance_m", "speed_mps", "look_ahead_m",
             "follow_radius_m", "leave_margin_m", "loop_radius_m", "hit_memory_m", "max_duration_s",
             "stall_s", "stall_distance_m", "plan"});
    r.get(e, "escape", "enabled", p.escape.enabled);
    if (const YAML::Node side = e["side"]) {
      const std::string s = r.text(side, "escape.side");
      if (s == "left") {
        p.escape.side = +1;
      } else if (s == "right") {
        p.escape.side = -1;
      } else if (s == "auto") {
        p.escape.side = 0;
      } else {
        r.fail(side, "escape.side", "expected auto, left or right");
      }
    }
    r.get(e, "escape", "wall_distance_m", p.escape.wall_distance_m);
    r.get(e, "escape", "speed_mps", p.escape.speed_mps);
    r.get(e, "escape", "look_ahead_m", p.escape.look_ahead_m);
    r.get(e, "escape", "pass_clearance_m", p.escape.pass_clearance_m);
    r.get(e, "escape", "follow_radius_m", p.escape.follow_radius_m);
    r.get(e, "escape", "leave_margin_m", p.escape.leave_margin_m);
    r.get(e, "escape", "loop_radius_m", p.escape.loop_radius_m);
    r.get(e, "escape", "hit_memory_m", p.escape.hit_memory_m);
    r.get(e, "escape", "max_duration_s", p.escape.max_duration_s);
    r.get(e, "escape", "stall_s", p.escape.stall_s);
    r.get(e, "escape", "stall_distance_m", p.escape.stall_distance_m);
    if (const YAML::Node m = e["plan"]) {
      r.allow(m, "escape.plan",
              {"resolution_m", "window_m", "max_range_m", "inscribed_margin_m", "inflation_m", "cost_weight",
               "replan_s", "carrot_m", "leave_clearance_m"});
      PlanParams& q = p.escape.plan;
      r.get(m, "escape.plan", "resolution_m", q.resolution_m);
      r.get(m, "escape.plan", "window_m", q.window_m);
      r.get(m, "escape.plan", "max_range_m", q.max_range_m);
      r.get(m, "escape.plan", "inscribed_margin_m", q.inscribed_margin_m);
      r.get(m, "escape.plan", "inflation_m", q.inflation_m);
      r.get(m, "escape.plan", "cost_weight", q.cost_weight);
      r.get(m, "escape.plan", "replan_s", q.replan_s);
      r.get(m, "escape.plan", "carrot_m", q.carrot_m);
      r.get(m, "escape.plan", "leave_clearance_m", q.leave_clearance_m);
    }
  }

  try {
    validate(p);
  } catch (const ParamError& e) {
    // Point at the offending section when validation (which knows no lines) fails.
    const std::string top = e.field().substr(0, e.field().find('.'));
    throw ParamError(name, line_of(root, top.c_str()), e.field(), e.problem());
  }
  return p;
}

void validate(const NavigatorParams& p) {
  const std::string& f = p.source.empty() ? std::string("<params>") : p.source;
  auto positive = [&](double v, const char* field) {
    if (!(v > 0.0) || !std::isfinite(v)) throw ParamError(f, 0, field, "must be > 0");
  };
  auto non_negative = [&](double v, const char* field) {
    if (!(v >= 0.0) || !std::isfinite(v)) throw ParamError(f, 0, field, "must be >= 0");
  };
  positive(p.scan_radius_m, "scan_radius_m");
  if (!std::isfinite(p.distance_offset_m)) throw ParamError(f, 0, "distance_offset_m", "must be finite");
  positive(p.constant_speed_mps, "constant_speed_mps");
  positive(p.arrival_tolerance_m, "arrival_tolerance_m");
  positive(p.default_max_speed_mps, "default_max_speed_mps");
  non_negative(p.creep_speed_mps, "creep_speed_mps");
  non_negative(p.creep_clearance_m, "creep_clearance_m");
  positive(p.max_delta_heading_rad, "max_delta_heading_deg");
  if (p.max_delta_heading_rad > std::numbers::pi)
    throw ParamError(f, 0, "max_delta_heading_deg", "must be <= 180");
  positive(p.max_delta_speed_mps, "max_delta_speed_mps");
  positive(p.default_dt_s, "default_dt_s");
  positive(p.input_deadline_s, "input_deadline_s");
  positive(p.command_valid_for_s, "command_valid_for_s");
  if (p.command_valid_for_s > 60.0) throw ParamError(f, 0, "command_valid_for_s", "must be <= 60");
  if (p.no_obstacle_distance_m) positive(*p.no_obstacle_distance_m, "no_obstacle.distance_m");
  if (!std::isfinite(p.no_obstacle_angle_rad))
    throw ParamError(f, 0, "no_obstacle.angle_deg", "must be finite");
  positive(p.velocity.output_scale, "velocity.output_scale");
  if (!(p.velocity.obstacle_sector_deg > 0.0 && p.velocity.obstacle_sector_deg <= 360.0)) {
    throw ParamError(f, 0, "velocity.obstacle_sector_deg", "must be in (0, 360]");
  }
  positive(p.commit.distance_m, "commit.distance_m");
  positive(p.commit.sector_rad, "commit.sector_deg");
  if (p.commit.sector_rad > 2 * std::numbers::pi)
    throw ParamError(f, 0, "commit.sector_deg", "must be <= 360");
  non_negative(p.commit.min_turn_rad, "commit.min_turn_deg");
  non_negative(p.commit.halted_speed_mps, "commit.halted_speed_mps");
  positive(p.stuck.window_s, "stuck.window_s");
  positive(p.stuck.min_progress_m, "stuck.min_progress_m");
  if (p.escape.side < -1 || p.escape.side > 1)
    throw ParamError(f, 0, "escape.side", "must be auto, left or right");
  positive(p.escape.wall_distance_m, "escape.wall_distance_m");
  positive(p.escape.speed_mps, "escape.speed_mps");
  positive(p.escape.look_ahead_m, "escape.look_ahead_m");
  non_negative(p.escape.pass_clearance_m, "escape.pass_clearance_m");
  positive(p.escape.loop_radius_m, "escape.loop_radius_m");
  non_negative(p.escape.hit_memory_m, "escape.hit_memory_m");
  positive(p.footprint_radius_m, "footprint_radius_m");
  non_negative(p.stuck.halted_s, "stuck.halted_s");
  non_negative(p.stuck.halted_speed_mps, "stuck.halted_speed_mps");
  positive(p.escape.follow_radius_m, "escape.follow_radius_m");
  if (p.escape.wall_distance_m < p.escape.pass_clearance_m) {
    throw ParamError(f, 0, "escape.wall_distance_m", "must be at least escape.pass_clearance_m");
  }
  if (p.escape.follow_radius_m <= p.escape.wall_distance_m) {
    throw ParamError(f, 0, "escape.follow_radius_m", "must exceed escape.wall_distance_m");
  }
  non_negative(p.escape.leave_margin_m, "escape.leave_margin_m");
  positive(p.escape.max_duration_s, "escape.max_duration_s");
  non_negative(p.escape.stall_s, "escape.stall_s");
  positive(p.escape.stall_distance_m, "escape.stall_distance_m");
  const PlanParams& q = p.escape.plan;
  positive(q.resolution_m, "escape.plan.resolution_m");
  positive(q.window_m, "escape.plan.window_m");
  const double cells = q.window_m / q.resolution_m;
  if (cells < 8.0 || cells > 4096.0) {
    throw ParamError(f, 0, "escape.plan.window_m", "must be 8 to 4096 cells of escape.plan.resolution_m");
  }
  positive(q.max_range_m, "escape.plan.max_range_m");
  non_negative(q.inscribed_margin_m, "escape.plan.inscribed_margin_m");
  non_negative(q.inflation_m, "escape.plan.inflation_m");
  non_negative(q.cost_weight, "escape.plan.cost_weight");
  positive(q.replan_s, "escape.plan.replan_s");
  positive(q.carrot_m, "escape.plan.carrot_m");
  non_negative(q.leave_clearance_m, "escape.plan.leave_clearance_m");
  if (p.seek_behavior.empty()) throw ParamError(f, 0, "behaviors.seek", "must name a behaviour");
  if (p.escape.behavior.empty()) throw ParamError(f, 0, "behaviors.escape", "must name a behaviour");
}

void apply_escape_option(NavigatorParams& params, std::string_view value) {
  if (value.empty()) throw ParamError("<command line>", 0, "--escape", "expected on, off or a behaviour id");
  if (value == "on" || value == "off") {
    params.escape.enabled = value == "on";
    return;
  }
  params.escape.enabled = true;
  params.escape.behavior = std::string(value);
}

NavigatorParams load_params(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw ParamError(path.string(), 0, "", "cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ParamError(path.string(), 0, "", "read error");
  return parse_params(ss.str(), path.string(), path.parent_path());
}

}  // namespace fzm::navigator
