#include "fleet.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "fzm/config/json.hpp"

namespace fzm::bench::fleet {

const char* to_string(Deployment d) {
  return d == Deployment::kPerRobot ? "per-robot" : "shared";
}

std::optional<Deployment> deployment_from(const std::string& name) {
  if (name == "per-robot") return Deployment::kPerRobot;
  if (name == "shared") return Deployment::kShared;
  return std::nullopt;
}

std::vector<std::string> participants(Deployment d, int robots) {
  if (d == Deployment::kShared) return {"navigator"};
  std::vector<std::string> out;
  for (int k = 1; k <= robots; ++k) out.push_back("nav" + std::to_string(k));
  return out;
}

std::vector<Placement> place(int robots, std::uint64_t steps, const Layout& layout) {
  const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(std::max(robots, 1)))));
  // The furthest a robot can go in the run, at its top speed from the first step.
  const double reach = layout.max_speed_mps * layout.dt_s * static_cast<double>(steps);
  const double to_goal = reach + layout.goal_margin_m;
  const double column_pitch = to_goal + layout.column_gap_m;
  std::vector<Placement> out;
  for (int i = 0; i < robots; ++i) {
    const int col = i % columns, row = i / columns;
    Placement p;
    p.id = "r" + std::to_string(i + 1);
    p.x = 2.0 + col * column_pitch;
    p.y = 2.0 + row * layout.row_spacing_m;
    p.goal_x = p.x + to_goal;
    p.goal_y = p.y;
    out.push_back(p);
  }
  return out;
}

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

std::string list(const std::vector<std::string>& names) {
  std::string out = "[";
  for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + names[i];
  return out + "]";
}

}  // namespace

std::string scenario_yaml(int robots, std::uint64_t steps, Deployment d, double startup_timeout_s,
                          double step_timeout_s, const Layout& layout) {
  const auto placed = place(robots, steps, layout);
  double x_max = 0, y_max = 0;
  for (const auto& p : placed) {
    x_max = std::max(x_max, p.goal_x);
    y_max = std::max(y_max, p.y);
  }
  // 2 m of floor beyond the furthest goal and the last row.
  const double w = x_max + 2.0, h = y_max + 2.0;
  std::ostringstream o;
  o << "# Written by fzm-bench-fleet: " << robots << " robot(s) on a grid, " << to_string(d)
    << " navigators, " << steps << " steps. Format: docs/sim.md.\n"
    << "name: fleet_" << robots << "_" << to_string(d) << "\n"
    << "description: " << robots
    << " robots heading east in an open hall, goals out of reach within the run\n"
    << "world:\n"
    << "  name: fleet_" << robots << "\n"
    << "  resolution_m: 0.05\n"
    << "  walls:\n"
    << "    - {id: south, from: [0, 0], to: [" << num(w) << ", 0]}\n"
    << "    - {id: north, from: [0, " << num(h) << "], to: [" << num(w) << ", " << num(h) << "]}\n"
    << "    - {id: west, from: [0, 0], to: [0, " << num(h) << "]}\n"
    << "    - {id: east, from: [" << num(w) << ", 0], to: [" << num(w) << ", " << num(h) << "]}\n"
    << "  robots:\n";
  for (const auto& p : placed) {
    o << "    - {id: " << p.id << ", start: {x: " << num(p.x) << ", y: " << num(p.y)
      << ", theta_deg: 0}, radius_m: 0.35, height_m: 0.6, max_speed_mps: " << num(layout.max_speed_mps)
      << ", kinematics: omni, max_accel_mps2: 1.0, sensors: {count: 16, fov_deg: 360, max_range_m: 5.0, "
         "min_range_m: 0.02, height_m: 0.3}}\n";
  }
  std::vector<std::string> ids;
  for (const auto& p : placed) ids.push_back(p.id);
  o << "clock: {dt_s: " << num(layout.dt_s)
    << ", mode: lockstep, startup_timeout_s: " << num(startup_timeout_s)
    << ", step_timeout_s: " << num(step_timeout_s) << "}\n"
    << "end: {step_limit: " << steps << "}\n"
    << "lockstep: {robots: " << list(ids) << ", participants: " << list(participants(d, robots)) << "}\n"
    << "goals:\n";
  for (const auto& p : placed) {
    o << "  - {robot: " << p.id << ", position: [" << num(p.goal_x) << ", " << num(p.goal_y)
      << "], tolerance_m: 0.3, max_speed_mps: " << num(layout.max_speed_mps) << "}\n";
  }
  return o.str();
}

std::string table(const std::vector<Figures>& runs) {
  std::ostringstream o;
  char buf[512];
  o << "| deployment | robots | steps | processes | steps/s (run) | steps/s (stepping) | robot-steps/s | "
       "CPU us/robot-step (run) | CPU us/robot-step (stepping) | barrier share | start-up s | timeouts | "
       "result |\n"
    << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (const auto& r : runs) {
    const auto stepping_cpu = r.stepping_cpu_us_per_robot_step();
    char cpu[32] = "-";
    if (stepping_cpu) std::snprintf(cpu, sizeof cpu, "%.0f", *stepping_cpu);
    std::snprintf(buf, sizeof buf,
                  "| %s | %d | %llu | %d | %.1f | %.1f | %.0f | %.0f | %s | %.2f | %.2f | %llu | %s |\n",
                  to_string(r.deployment), r.robots, static_cast<unsigned long long>(r.steps), r.processes,
                  r.steps_per_s(), r.stepping_steps_per_s(), r.robot_steps_per_s(), r.cpu_us_per_robot_step(),
                  cpu, r.barrier_share(), r.startup_wall_s,
                  static_cast<unsigned long long>(r.lockstep_timeouts),
                  r.ok ? "ok" : ("FAILED: " + r.failure).c_str());
    o << buf;
  }
  return o.str();
}

std::string json(const std::vector<Figures>& runs, const std::string& command, const std::string& date) {
  using config::json_number;
  using config::json_string;
  std::ostringstream o;
  o << "{\"benchmark\":\"fzm-bench-fleet\",\"date\":" << json_string(date)
    << ",\"command\":" << json_string(command) << ",\"runs\":[";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    const auto stepping_cpu = r.stepping_cpu_us_per_robot_step();
    o << (i ? "," : "") << "{\"deployment\":" << json_string(to_string(r.deployment))
      << ",\"robots\":" << r.robots << ",\"steps_requested\":" << r.steps_requested
      << ",\"steps\":" << r.steps << ",\"processes\":" << r.processes
      << ",\"end_reason\":" << json_string(r.end_reason) << ",\"lockstep_timeouts\":" << r.lockstep_timeouts
      << ",\"collisions\":" << r.collisions << ",\"wall_time_s\":" << json_number(r.wall_time_s)
      << ",\"startup_wall_s\":" << json_number(r.startup_wall_s)
      << ",\"stepping_wall_s\":" << json_number(r.stepping_wall_s)
      << ",\"barrier_wait_s\":" << json_number(r.barrier_wait_s) << ",\"cpu_s\":" << json_number(r.cpu_s)
      << ",\"sim_cpu_s\":" << json_number(r.sim_cpu_s)
      << ",\"navigator_cpu_s\":" << json_number(r.navigator_cpu_s)
      << ",\"stepping_cpu_s\":" << (r.stepping_cpu_s ? json_number(*r.stepping_cpu_s) : "null")
      << ",\"steps_per_s\":" << json_number(r.steps_per_s())
      << ",\"stepping_steps_per_s\":" << json_number(r.stepping_steps_per_s())
      << ",\"robot_steps_per_s\":" << json_number(r.robot_steps_per_s())
      << ",\"cpu_us_per_robot_step\":" << json_number(r.cpu_us_per_robot_step())
      << ",\"stepping_cpu_us_per_robot_step\":" << (stepping_cpu ? json_number(*stepping_cpu) : "null")
      << ",\"barrier_share\":" << json_number(r.barrier_share()) << ",\"ok\":" << (r.ok ? "true" : "false")
      << ",\"failure\":" << json_string(r.failure) << "}";
  }
  o << "]}";
  return o.str();
}

}  // namespace fzm::bench::fleet
