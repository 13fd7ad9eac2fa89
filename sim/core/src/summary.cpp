#include "fzm/sim/summary.hpp"

#include "fzm/config/json.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace fzm::sim {

Summary summarize(const Simulation& sim, EndReason end) {
  Summary s;
  s.scenario = sim.scenario().name;
  s.mode = sim.scenario().clock.mode == ClockMode::kLockstep ? "lockstep" : "realtime";
  s.end = end;
  s.goals = sim.goals();
  s.goals_met = sim.all_goals_met();
  s.collisions = sim.collision_count();
  s.steps = sim.step();
  s.sim_time_s = sim.time_s();
  for (const auto& r : sim.robots()) {
    s.robots.push_back({r.spec().id, r.path_length(), r.collisions(), r.refused(), r.pose()});
    s.refused_commands += r.refused();
  }
  for (const auto& a : sim.arms()) {
    s.arms.push_back({a.spec().id, a.collisions(), a.refused(), a.position()});
    s.refused_commands += a.refused();
  }
  s.state_hash = Simulation::hex(sim.state_hash());
  return s;
}

namespace {

const char* reason_names[] = {"goals_met",  "error",       "bad_config",         "step_limit",
                              "time_limit", "interrupted", "controllers_silent", "collision"};

EndReason reason_from(const std::string& s) {
  for (int i = 0; i < 8; ++i) {
    if (s == reason_names[i]) return static_cast<EndReason>(i);
  }
  throw std::runtime_error("summary: unknown end reason '" + s + "'");
}

}  // namespace

std::string to_json(const Summary& s) {
  std::ostringstream o;
  o << "{\"scenario\":" << config::json_string(s.scenario) << ",\"mode\":" << config::json_string(s.mode)
    << ",\"end_reason\":" << config::json_string(to_string(s.end))
    << ",\"exit_status\":" << static_cast<int>(s.end) << ",\"goals_met\":" << (s.goals_met ? "true" : "false")
    << ",\"goals\":[";
  for (std::size_t i = 0; i < s.goals.size(); ++i) {
    const auto& g = s.goals[i];
    o << (i ? "," : "") << "{\"subject\":" << config::json_string(g.subject)
      << ",\"kind\":" << config::json_string(g.kind) << ",\"met\":" << (g.met ? "true" : "false")
      << ",\"met_step\":" << g.met_step << ",\"distance\":" << config::json_number(g.distance)
      << (g.arrival_refused ? ",\"arrival_refused\":true" : "") << "}";
  }
  o << "],\"collisions\":" << s.collisions << ",\"steps\":" << s.steps
    << ",\"sim_time_s\":" << config::json_number(s.sim_time_s)
    << ",\"wall_time_s\":" << config::json_number(s.wall_time_s)
    << ",\"lockstep_timeouts\":" << s.lockstep_timeouts << ",\"steps_answered\":" << s.steps_answered
    << ",\"first_answered_step\":" << s.first_answered_step
    << ",\"startup_wall_s\":" << config::json_number(s.startup_wall_s)
    << ",\"stepping_wall_s\":" << config::json_number(s.stepping_wall_s)
    << ",\"barrier_wait_s\":" << config::json_number(s.barrier_wait_s)
    << ",\"refused_commands\":" << s.refused_commands << ",\"robots\":[";
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const auto& r = s.robots[i];
    o << (i ? "," : "") << "{\"id\":" << config::json_string(r.id)
      << ",\"path_length_m\":" << config::json_number(r.path_length_m) << ",\"collisions\":" << r.collisions
      << ",\"refused_commands\":" << r.refused_commands
      << ",\"final_pose\":{\"x\":" << config::json_number(r.final_pose.x)
      << ",\"y\":" << config::json_number(r.final_pose.y)
      << ",\"theta_rad\":" << config::json_number(r.final_pose.theta) << "}}";
  }
  o << "],\"arms\":[";
  for (std::size_t i = 0; i < s.arms.size(); ++i) {
    const auto& a = s.arms[i];
    o << (i ? "," : "") << "{\"id\":" << config::json_string(a.id) << ",\"collisions\":" << a.collisions
      << ",\"refused_commands\":" << a.refused_commands << ",\"final_joints_rad\":[";
    for (std::size_t j = 0; j < a.final_joints_rad.size(); ++j)
      o << (j ? "," : "") << config::json_number(a.final_joints_rad[j]);
    o << "]}";
  }
  o << "],\"state_hash\":" << config::json_string(s.state_hash) << "}";
  return o.str();
}

Summary summary_from_json(const std::string& json) {
  try {
    const YAML::Node n = YAML::Load(json);
    Summary s;
    s.scenario = n["scenario"].as<std::string>();
    s.mode = n["mode"].as<std::string>();
    s.end = reason_from(n["end_reason"].as<std::string>());
    s.goals_met = n["goals_met"].as<bool>();
    for (const auto& g : n["goals"]) {
      s.goals.push_back({g["subject"].as<std::string>(), g["kind"].as<std::string>(), g["met"].as<bool>(),
                         g["met_step"].as<std::uint64_t>(), g["distance"].as<double>(),
                         g["arrival_refused"] && g["arrival_refused"].as<bool>()});
    }
    s.collisions = n["collisions"].as<std::uint32_t>();
    s.steps = n["steps"].as<std::uint64_t>();
    s.sim_time_s = n["sim_time_s"].as<double>();
    s.wall_time_s = n["wall_time_s"].as<double>();
    s.lockstep_timeouts = n["lockstep_timeouts"].as<std::uint64_t>();
    s.refused_commands = n["refused_commands"].as<std::uint64_t>();
    if (n["steps_answered"]) s.steps_answered = n["steps_answered"].as<std::uint64_t>();
    if (n["first_answered_step"]) s.first_answered_step = n["first_answered_step"].as<std::uint64_t>();
    if (n["startup_wall_s"]) s.startup_wall_s = n["startup_wall_s"].as<double>();
    if (n["stepping_wall_s"]) s.stepping_wall_s = n["stepping_wall_s"].as<double>();
    if (n["barrier_wait_s"]) s.barrier_wait_s = n["barrier_wait_s"].as<double>();
    for (const auto& r : n["robots"]) {
      const auto p = r["final_pose"];
      s.robots.push_back({r["id"].as<std::string>(),
                          r["path_length_m"].as<double>(),
                          r["collisions"].as<std::uint32_t>(),
                          r["refused_commands"].as<std::uint32_t>(),
                          {p["x"].as<double>(), p["y"].as<double>(), p["theta_rad"].as<double>()}});
    }
    for (const auto& a : n["arms"]) {
      s.arms.push_back({a["id"].as<std::string>(), a["collisions"].as<std::uint32_t>(),
                        a["refused_commands"].as<std::uint32_t>(),
                        a["final_joints_rad"].as<std::vector<double>>()});
    }
    s.state_hash = n["state_hash"].as<std::string>();
    return s;
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(std::string("summary: not a run summary: ") + e.what());
  }
}

std::string to_text(const Summary& s) {
  std::ostringstream o;
  char buf[256];
  o << "scenario     " << s.scenario << " (" << s.mode << ")\n";
  o << "result       " << to_string(s.end) << " (exit status " << static_cast<int>(s.end) << ")\n";
  o << "goals        " << (s.goals.empty() ? "none" : (s.goals_met ? "all met" : "not all met")) << "\n";
  for (const auto& g : s.goals) {
    std::snprintf(buf, sizeof buf, "  %-18s %-9s %-8s distance %.3f%s\n", g.subject.c_str(), g.kind.c_str(),
                  g.met ? "met" : "not met", g.distance, g.kind == "joints" ? " rad" : " m");
    o << buf;
  }
  o << "collisions   " << s.collisions << "\n";
  std::snprintf(buf, sizeof buf, "steps        %llu (%.2f s simulated, %.2f s wall)\n",
                static_cast<unsigned long long>(s.steps), s.sim_time_s, s.wall_time_s);
  o << buf;
  for (const auto& r : s.robots) {
    std::snprintf(buf, sizeof buf, "robot %-6s path %.2f m, collisions %u, refused commands %u\n",
                  r.id.c_str(), r.path_length_m, r.collisions, r.refused_commands);
    o << buf;
  }
  for (const auto& a : s.arms) {
    o << "arm " << a.id << "  collisions " << a.collisions << ", refused commands " << a.refused_commands
      << "\n";
  }
  o << "timeouts     " << s.lockstep_timeouts << " lockstep step(s) timed out\n";
  std::snprintf(buf, sizeof buf,
                "answered     %llu of %llu steps by every awaited controller within the step (first: %llu)\n",
                static_cast<unsigned long long>(s.steps_answered), static_cast<unsigned long long>(s.steps),
                static_cast<unsigned long long>(s.first_answered_step));
  o << buf;
  if (s.mode == "lockstep") {
    std::snprintf(
        buf, sizeof buf,
        "wall         %.2f s to the end of step 0, %.2f s for the rest, %.2f s of it in the barrier\n",
        s.startup_wall_s, s.stepping_wall_s, s.barrier_wait_s);
    o << buf;
  }
  o << "state hash   " << s.state_hash << "\n";
  return o.str();
}

}  // namespace fzm::sim
