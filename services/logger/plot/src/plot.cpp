#include "fzm/logger/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <set>

#include "fzm/figures/from_msg.hpp"
#include "fzm/logger/contracts.hpp"
#include "fzm/logger/decode.hpp"
#include "fzm/logger/readback.hpp"
#include "fzm/msg/arm.h"
#include "fzm/msg/description.h"
#include "fzm/msg/mission.h"
#include "fzm/msg/mobile.h"
#include "fzm/msg/sim.h"

namespace fzm::logger {

namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------- layout check

bool same_struct(const TypeRegistry& a, std::string_view na, const TypeRegistry& b, std::string_view nb,
                 int depth);

bool same_type(const TypeRegistry& a, const TypeRef& x, const TypeRegistry& b, const TypeRef& y, int depth) {
  if (x.kind != y.kind) return false;
  switch (x.kind) {
    case TypeRef::Kind::kPrimitive:
      return x.primitive == y.primitive;
    case TypeRef::Kind::kString:
      return x.bound == y.bound;
    case TypeRef::Kind::kSequence:
      return x.bound == y.bound && x.element && y.element && same_type(a, *x.element, b, *y.element, depth);
    case TypeRef::Kind::kEnum: {
      const EnumDef* ea = a.find_enum(x.name);
      const EnumDef* eb = b.find_enum(y.name);
      return ea != nullptr && eb != nullptr && ea->enumerators == eb->enumerators;
    }
    case TypeRef::Kind::kStruct:
      return same_struct(a, x.name, b, y.name, depth + 1);
  }
  return false;
}

// The same wire layout and member names: the generated type reads the
// stored bytes as they were meant.
bool same_struct(const TypeRegistry& a, std::string_view na, const TypeRegistry& b, std::string_view nb,
                 int depth) {
  if (depth > 32) return false;
  const StructDef* sa = a.find_struct(na);
  const StructDef* sb = b.find_struct(nb);
  if (sa == nullptr || sb == nullptr || sa->fields.size() != sb->fields.size()) return false;
  for (std::size_t i = 0; i < sa->fields.size(); ++i) {
    if (sa->fields[i].name != sb->fields[i].name ||
        !same_type(a, sa->fields[i].type, b, sb->fields[i].type, depth))
      return false;
  }
  return true;
}

// ---------------------------------------------------------------- decoding

struct Wanted {
  const char* topic;
  const char* type;
};
constexpr Wanted kWanted[] = {
    {PlotTopics::kWorld, "fzm::msg::WorldObstacles"},
    {PlotTopics::kMobileState, "fzm::msg::MobileState"},
    {PlotTopics::kCollision, "fzm::msg::CollisionEvent"},
    {PlotTopics::kLocalGoal, "fzm::msg::LocalGoal"},
    {PlotTopics::kPlan, "fzm::msg::Plan"},
    {PlotTopics::kMap, "fzm::msg::TopologicalMap"},
    {PlotTopics::kArmState, "fzm::msg::ArmState"},
    {PlotTopics::kArmTarget, "fzm::msg::ArmTarget"},
    {PlotTopics::kArmProximity, "fzm::msg::LinkProximity"},
    {PlotTopics::kDescription, "fzm::msg::RobotDescription"},
    {PlotTopics::kTracks, "fzm::msg::TrackedObstacles"},
};

// "arm/adept/link2" -> "adept"; "robot/r1" -> "r1" (with `prefix` "robot/"); else empty.
std::string owner(const std::string& body, const std::string& prefix) {
  if (body.rfind(prefix, 0) != 0) return {};
  const auto end = body.find('/', prefix.size());
  return body.substr(prefix.size(), end == std::string::npos ? std::string::npos : end - prefix.size());
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", s);
  return buf;
}

std::string window_text(const PlotOptions& o) {
  if (!o.from_s && !o.to_s) return {};
  return " between " + (o.from_s ? seconds(*o.from_s) : std::string("the start")) + " and " +
         (o.to_s ? seconds(*o.to_s) + " s" : std::string("the end"));
}

double path_length(const figures::RobotPath& r) {
  double len = 0.0;
  for (std::size_t i = 1; i < r.samples.size(); ++i)
    len += std::hypot(r.samples[i].position.x - r.samples[i - 1].position.x,
                      r.samples[i].position.y - r.samples[i - 1].position.y);
  return len;
}

}  // namespace

RecordedRun extract(LogFile& log, const PlotOptions& options) {
  if (options.from_s && options.to_s && !(*options.to_s > *options.from_s))
    throw PlotError("--from/--to: the window " + seconds(*options.from_s) + ".." + seconds(*options.to_s) +
                    " s is empty");
  const auto ns = [](double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); };
  const std::int64_t from = options.from_s ? ns(*options.from_s) : std::numeric_limits<std::int64_t>::min();
  const std::int64_t to = options.to_s ? ns(*options.to_s) : std::numeric_limits<std::int64_t>::max();
  const auto in_window = [&](std::int64_t t) { return t >= from && t <= to; };
  const auto selected = [&](const std::string& id) { return options.robot.empty() || options.robot == id; };

  RecordedRun run;
  const StoredDecoders stored(log.types());
  std::map<std::int64_t, std::string> topic_of;  // id -> figure topic
  for (const Wanted& w : kWanted) {
    const StoredTopic* t = log.find_topic(w.topic);
    if (t == nullptr || t->samples == 0) continue;
    const TypeRegistry* reg = stored.registry(t->info.type_name);
    if (t->info.type_name != w.type || reg == nullptr ||
        !same_struct(*reg, t->info.type_name, contract_registry(), w.type, 0)) {
      run.warnings.push_back(std::string(w.topic) + ": recorded as " + t->info.type_name +
                             " with another layout than this build's " + w.type + "; left out");
      continue;
    }
    topic_of[t->id] = w.topic;
  }

  figures::MobileRunBuilder mobile;
  std::set<std::string> robots_all, arms_all;  // every id in the file, for --robot's error
  std::set<std::string> robots_drawn;
  std::map<std::string, msg::LocalGoal> goals;
  std::map<std::string, figures::ArmScene> arms;
  std::vector<figures::ArmObstacle> arm_obstacles;
  std::map<std::string, figures::ArmGeometry> described_arms;
  struct Clearance {
    double m = std::numeric_limits<double>::infinity();
    std::size_t link = 0;  // 1-based
  };
  std::map<std::string, Clearance> clearance;  // by arm: the smallest link-obstacle distance reported
  std::set<std::string> static_seen;
  std::vector<msg::CollisionEvent> collisions;
  bool any_state = false;
  const auto note_state = [&](std::uint64_t step, std::int64_t stamp) {
    const double t = static_cast<double>(stamp) * 1e-9;
    if (!any_state) {
      run.first_step = run.last_step = step;
      run.first_s = run.last_s = t;
      any_state = true;
    }
    run.first_step = std::min(run.first_step, step);
    run.last_step = std::max(run.last_step, step);
    run.first_s = std::min(run.first_s, t);
    run.last_s = std::max(run.last_s, t);
  };

  std::vector<std::int64_t> ids;
  for (const auto& [id, name] : topic_of) ids.push_back(id);
  if (!ids.empty()) {
    log.for_each_sample(ids, [&](const StoredSample& s) {
      const std::string& topic = topic_of.at(s.topic_id);
      bool ok = true;
      if (topic == PlotTopics::kWorld) {
        msg::WorldObstacles w;
        if ((ok = decode_generated(s, w)) && w.stamp_ns() <= to) {
          if (!in_window(w.stamp_ns())) {
            // Before the window: its static geometry counts, its moving obstacles do not.
            auto& obs = w.obstacles();
            obs.erase(
                std::remove_if(obs.begin(), obs.end(), [](const msg::Obstacle& o) { return o.moving(); }),
                obs.end());
          }
          mobile.add(w);
          for (const auto& o : w.obstacles()) {
            if (!o.moving() && !static_seen.insert(o.id()).second) continue;
            arm_obstacles.push_back(figures::arm_obstacle(o, o.moving() ? w.step() : 0));
          }
        }
      } else if (topic == PlotTopics::kMobileState) {
        msg::MobileState m;
        if ((ok = decode_generated(s, m))) {
          const std::string id = m.robot_id().to_string();
          robots_all.insert(id);
          if (selected(id) && in_window(m.stamp_ns())) {
            mobile.add(m);
            robots_drawn.insert(id);
            ++run.mobile_states;
            note_state(m.step(), m.stamp_ns());
          }
        }
      } else if (topic == PlotTopics::kTracks) {
        msg::TrackedObstacles t;
        if ((ok = decode_generated(s, t)) && selected(t.robot_id().to_string()) && in_window(t.stamp_ns()))
          mobile.add(t);
      } else if (topic == PlotTopics::kCollision) {
        msg::CollisionEvent e;
        if ((ok = decode_generated(s, e)) && in_window(e.stamp_ns())) collisions.push_back(e);
      } else if (topic == PlotTopics::kLocalGoal) {
        msg::LocalGoal g;
        if ((ok = decode_generated(s, g)) && g.active()) goals[g.robot_id().to_string()] = g;
      } else if (topic == PlotTopics::kPlan) {
        msg::Plan p;
        if ((ok = decode_generated(s, p)) && selected(p.robot_id().to_string())) mobile.add(p);
      } else if (topic == PlotTopics::kMap) {
        msg::TopologicalMap m;
        if ((ok = decode_generated(s, m))) mobile.add(m);
      } else if (topic == PlotTopics::kArmState) {
        msg::ArmState a;
        if ((ok = decode_generated(s, a))) {
          const std::string id = a.arm_id().to_string();
          arms_all.insert(id);
          if (selected(id) && in_window(a.stamp_ns())) {
            arms[id].trajectory.push_back({a.step(), a.joint_position_rad()});
            note_state(a.step(), a.stamp_ns());
          }
        }
      } else if (topic == PlotTopics::kDescription) {
        msg::RobotDescription d;
        if ((ok = decode_generated(s, d))) {
          mobile.add(d);
          if (d.kind() == msg::ROBOT_ARM) described_arms[d.id().to_string()] = figures::arm_geometry(d.arm());
        }
      } else if (topic == PlotTopics::kArmProximity) {
        msg::LinkProximity p;
        if ((ok = decode_generated(s, p)) && selected(p.arm_id().to_string()) && in_window(p.stamp_ns())) {
          Clearance& c = clearance[p.arm_id().to_string()];
          for (std::size_t j = 0; j < p.links().size(); ++j) {
            const auto& d = p.links()[j];
            // Left distances are negative (docs/arm.md), as fzm::arm::RunRecorder reads them.
            for (const auto& [detected, m] :
                 {std::pair{d.left_detected(), -d.left_m()}, {d.right_detected(), d.right_m()}}) {
              if (detected && m < c.m) c = {m, j + 1};
            }
          }
        }
      } else if (topic == PlotTopics::kArmTarget) {
        msg::ArmTarget t;
        if ((ok = decode_generated(s, t))) {
          const std::string id = t.arm_id().to_string();
          if (selected(id)) arms[id].target_rad = t.joint_target_rad();
        }
      }
      if (!ok) ++run.undecodable;
      return true;
    });
  }
  if (run.undecodable > 0)
    run.warnings.push_back(std::to_string(run.undecodable) + " undecodable samples left out");
  if (!options.robot.empty() && robots_all.count(options.robot) == 0 && arms_all.count(options.robot) == 0) {
    const auto list = [](const std::set<std::string>& s) {
      std::string out;
      for (const auto& id : s) out += (out.empty() ? "" : ", ") + id;
      return out.empty() ? std::string("none") : out;
    };
    throw PlotError("--robot " + options.robot + ": not in " + log.path() + " (robots: " + list(robots_all) +
                    "; arms: " + list(arms_all) + ")");
  }

  // Robots: radius (the description's unless overridden) and goal, only for those drawn.
  for (const auto& id : robots_drawn) {
    const auto r = options.robot_radius_m.find(id);
    if (r != options.robot_radius_m.end()) mobile.set_robot(id, r->second);
    const auto g = goals.find(id);
    if (g != goals.end())
      mobile.set_goal(id, {g->second.position().x_m(), g->second.position().y_m()}, g->second.tolerance_m());
  }
  for (const auto& e : collisions) {
    const std::string r =
        !owner(e.body_a(), "robot/").empty() ? owner(e.body_a(), "robot/") : owner(e.body_b(), "robot/");
    if (!r.empty() && robots_drawn.count(r) > 0) mobile.add(e);
  }

  const std::string title = !options.title.empty() ? options.title
                            : log.meta().count("label") > 0 && !log.meta().at("label").empty()
                                ? log.meta().at("label")
                                : fs::path(log.path()).stem().string();
  const std::string span = "steps " + std::to_string(run.first_step) + "-" + std::to_string(run.last_step) +
                           " (t = " + seconds(run.first_s) + "-" + seconds(run.last_s) + " s)";
  if (!robots_drawn.empty()) {
    run.mobile = mobile.scene(title);
    std::string caption = span;
    for (const auto& r : run.mobile.robots) {
      char buf[96];
      std::snprintf(buf, sizeof buf, ", %s path %.2f m", r.id.c_str(), path_length(r));
      caption += buf;
    }
    if (!run.mobile.collisions.empty())
      caption += ", " + std::to_string(run.mobile.collisions.size()) + " contacts";
    run.mobile.caption = options.caption.empty() ? caption : options.caption;
  }
  // An arm alone is titled as the run (it goes to -o, figure_files()); beside others, with its id.
  std::size_t drawable_arms = 0;
  for (const auto& [id, scene] : arms) {
    const bool has_geometry = options.arm_geometry.count(id) > 0 || described_arms.count(id) > 0;
    drawable_arms += !scene.trajectory.empty() && has_geometry ? 1 : 0;
  }
  const bool arm_alone = robots_drawn.empty() && drawable_arms == 1;
  for (auto& [id, scene] : arms) {
    if (scene.trajectory.empty()) continue;
    auto& tr = scene.trajectory;
    std::stable_sort(tr.begin(), tr.end(), [](const auto& a, const auto& b) { return a.step < b.step; });
    tr.erase(std::unique(tr.begin(), tr.end(), [](const auto& a, const auto& b) { return a.step == b.step; }),
             tr.end());
    scene.title = arm_alone ? title : title + " - " + id;
    scene.obstacles = arm_obstacles;
    if (const auto g = options.arm_geometry.find(id); g != options.arm_geometry.end()) {
      scene.arm = g->second;
    } else if (const auto d = described_arms.find(id); d != described_arms.end()) {
      scene.arm = d->second;
    }
    std::size_t contacts = 0;
    for (const auto& e : collisions) {
      if (owner(e.body_a(), "arm/") == id || owner(e.body_b(), "arm/") == id) {
        scene.collisions.push_back({e.position().x_m(), e.position().y_m()});
        ++contacts;
      }
    }
    scene.caption = !options.caption.empty()
                        ? options.caption
                        : span + ", " + std::to_string(tr.size()) + " arm states" +
                              (contacts > 0 ? ", " + std::to_string(contacts) + " contacts" : "");
    if (const auto c = clearance.find(id); c != clearance.end() && std::isfinite(c->second.m)) {
      char buf[96];
      std::snprintf(buf, sizeof buf, ", min clearance %.3f m (link %zu)", c->second.m, c->second.link);
      scene.caption += buf;
    }
    run.arms.emplace(id, std::move(scene));
  }
  return run;
}

std::vector<fs::path> figure_files(const RecordedRun& run, const fs::path& output) {
  std::vector<fs::path> out;
  const bool mobile = !run.mobile.robots.empty();
  if (mobile) out.push_back(output);
  std::size_t drawable = 0;
  for (const auto& [id, scene] : run.arms) drawable += scene.arm.links_m.empty() ? 0 : 1;
  for (const auto& [id, scene] : run.arms) {
    if (scene.arm.links_m.empty()) continue;
    if (!mobile && drawable == 1) {
      out.push_back(output);
    } else {
      fs::path f = output;
      f.replace_filename(output.stem().string() + "_" + id + output.extension().string());
      out.push_back(f);
    }
  }
  return out;
}

std::vector<fs::path> plot(LogFile& log, const PlotOptions& options, std::ostream& warn) {
  if (options.width_px < 100 || options.width_px > 10000)
    throw PlotError("--width " + std::to_string(options.width_px) + ": must be 100..10000 pixels");
  const int height = options.height_px > 0 ? options.height_px : options.width_px * 4 / 5;
  if (height < 100 || height > 10000)
    throw PlotError("--height " + std::to_string(height) + ": must be 100..10000 pixels");
  figures::FileFormat format = figures::FileFormat::kPng;
  try {
    format = figures::format_of(options.output);  // the name is checked before any work
  } catch (const figures::FigureError& e) {
    throw PlotError(std::string("-o ") + options.output.string() +
                    ": the name must end in .png, .svg or .pdf");
  }

  const RecordedRun run = extract(log, options);
  for (const auto& w : run.warnings) warn << "fzm plot: " << w << "\n";
  const bool mobile = !run.mobile.robots.empty();
  std::vector<std::string> no_geometry;
  for (const auto& [id, scene] : run.arms) {
    if (scene.arm.links_m.empty()) no_geometry.push_back(id);
  }
  const auto files = figure_files(run, options.output);
  if (files.empty()) {
    if (!no_geometry.empty())
      throw PlotError("arm " + no_geometry.front() + ": its geometry is not in the recording (no " +
                      PlotTopics::kDescription + " sample for it)");
    throw PlotError(log.path() + ": nothing to draw: no " + PlotTopics::kMobileState + " or " +
                    PlotTopics::kArmState + " sample" + window_text(options) +
                    (options.robot.empty() ? "" : " for " + options.robot));
  }
  if (format != figures::FileFormat::kPng && files.size() > (mobile ? 1U : 0U))
    throw PlotError(files.back().string() + ": arm figures are PNG only");
  for (const auto& id : no_geometry)
    warn << "fzm plot: arm " << id << " left out: its geometry is not in the recording (no "
         << PlotTopics::kDescription << " sample for it)\n";

  std::size_t i = 0;
  if (mobile) {
    figures::MobileOptions o;
    o.width_px = options.width_px;
    o.height_px = height;
    o.footprints = options.footprints;
    o.region = options.region;
    figures::write_figure(run.mobile, files[i++], o);
  }
  for (const auto& [id, scene] : run.arms) {
    if (scene.arm.links_m.empty()) continue;
    figures::ArmOptions o;
    o.width_px = options.width_px;
    o.height_px = height;
    o.poses = options.arm_poses;
    figures::write_png(scene, files[i++], o);
  }
  return files;
}

}  // namespace fzm::logger
