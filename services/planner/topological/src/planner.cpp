#include "fzm/planner/planner.hpp"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "fzm/geometry/polygon.hpp"
#include "fzm/planner/csr_graph.hpp"
#include "fzm/planner/dijkstra.hpp"

namespace fzm::planner {

std::string_view to_string(Action action) {
  switch (action) {
    case Action::kFollowCorridor:
      return "follow-corridor";
    case Action::kTraverseJunction:
      return "traverse-junction";
    case Action::kTraverseRoom:
      return "traverse-room";
    case Action::kGetCloseTo:
      return "get-close-to";
    case Action::kCross:
      return "cross";
  }
  return "?";
}

std::string_view to_string(Verb verb) {
  switch (verb) {
    case Verb::kFollowCorridor:
      return "follow-corridor";
    case Verb::kTraverseCorridor:
      return "traverse-corridor";
    case Verb::kTraverseJunction:
      return "traverse-junction";
    case Verb::kReverseJunction:
      return "reverse-junction";
    case Verb::kTraverseRoom:
      return "traverse-room";
    case Verb::kGetCloseTo:
      return "get-close-to";
    case Verb::kCross:
      return "cross";
  }
  return "?";
}

std::vector<Verb> chapter_verbs(const std::vector<PlanStep>& steps) {
  std::vector<Verb> out;
  out.reserve(steps.size());
  const auto is = [&](std::size_t i, Action a) { return i < steps.size() && steps[i].action == a; };
  for (std::size_t i = 0; i < steps.size(); ++i) {
    switch (steps[i].action) {
      case Action::kFollowCorridor: {
        const bool at_junction = (i > 0 && is(i - 1, Action::kTraverseJunction)) || is(i + 1, Action::kTraverseJunction);
        out.push_back(at_junction ? Verb::kFollowCorridor : Verb::kTraverseCorridor);
        break;
      }
      case Action::kTraverseJunction:
        out.push_back(i > 0 && is(i - 1, Action::kCross) ? Verb::kReverseJunction : Verb::kTraverseJunction);
        break;
      case Action::kTraverseRoom:
        out.push_back(Verb::kTraverseRoom);
        break;
      case Action::kGetCloseTo:
        out.push_back(Verb::kGetCloseTo);
        break;
      case Action::kCross:
        out.push_back(Verb::kCross);
        break;
    }
  }
  return out;
}

std::string plan_prose(const std::vector<PlanStep>& steps, const TopologicalMap& map) {
  const std::vector<Verb> verbs = chapter_verbs(steps);
  const auto sector_step = [&](std::size_t i) {
    const Action a = steps[i].action;
    return a == Action::kFollowCorridor || a == Action::kTraverseJunction || a == Action::kTraverseRoom;
  };
  const auto kind_of = [&](std::size_t i) {
    return std::string(to_string(map.sectors().at(steps[i].sector).kind));
  };
  std::vector<std::string> phrases;
  bool door_approached = false;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const PlanStep& step = steps[i];
    std::string phrase;
    if (sector_step(i)) {
      const std::string_view verb = to_string(verbs[i]);
      phrase = std::string(verb.substr(0, verb.find('-'))) + " " + kind_of(i) + " " + step.object;
      // "up to" names where the step ends when that is a door or a junction.
      if (i + 1 < steps.size() && steps[i + 1].action == Action::kGetCloseTo && i + 2 < steps.size()) {
        phrase += " up to door " + steps[i + 1].object;
      } else if (i + 1 < steps.size() && steps[i + 1].action == Action::kTraverseJunction) {
        phrase += " up to junction " + steps[i + 1].object;
      }
      phrase = "then " + phrase;
    } else if (step.action == Action::kCross) {
      phrase = "then cross it";
    } else if (i + 1 < steps.size()) {  // get-close-to a door: the first runs on from its approach
      phrase = std::string(door_approached ? "then " : "") + "get-close-to door " + step.object;
      door_approached = true;
    } else {  // the goal: "the desk" when it is named after a piece of furniture of its sector
      bool furniture = false;
      for (const Obstacle& o : map.sectors().at(step.sector).obstacles) furniture = furniture || o.id == step.object;
      phrase = furniture ? "get-close-to the " + step.object : "get-close-to goal position";
    }
    phrases.push_back(std::move(phrase));
  }
  std::string out;
  for (std::size_t i = 0; i < phrases.size(); ++i) {
    std::string p = phrases[i];
    if (p.rfind("then ", 0) == 0 && (i == 0 || i + 1 == phrases.size())) p = p.substr(5);
    if (i == 0) p = "first " + p;
    if (i + 1 == phrases.size() && i > 0) p = "and finally " + p;
    out += (i == 0 ? "" : ", ") + p;
  }
  return out + ".";
}

std::string_view to_string(StepState state) {
  switch (state) {
    case StepState::kActive:
      return "active";
    case StepState::kDone:
      return "done";
    case StepState::kBlocked:
      return "blocked";
    case StepState::kFailed:
      return "failed";
  }
  return "?";
}

namespace {

PlanError error(PlanError::Code code, std::string message) {
  return PlanError{code, std::move(message)};
}

std::optional<double> parse_number(std::string_view text) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

Action sector_action(SectorKind kind) {
  switch (kind) {
    case SectorKind::kCorridor:
      return Action::kFollowCorridor;
    case SectorKind::kJunction:
      return Action::kTraverseJunction;
    case SectorKind::kRoom:
      return Action::kTraverseRoom;
  }
  return Action::kTraverseRoom;
}

// A pose d in front of a gateway side (inside its sector), facing the gateway.
Pose2 in_front_of(const Pose2& side, double d) {
  const Vec2 p = side.position() + d * geometry::heading(side.theta);
  return {p.x, p.y, geometry::wrap_angle(side.theta + std::numbers::pi)};
}

// A pose d past a gateway side (inside its sector), facing away from the gateway.
Pose2 past(const Pose2& side, double d) {
  const Vec2 p = side.position() + d * geometry::heading(side.theta);
  return {p.x, p.y, side.theta};
}

// Vertex numbering: the sides of gateway g are vertices first[g] ..
// first[g+1)-1 (2g+s while every gateway has two sides), then the query's
// start and goal. A door onto two sectors has a fourth vertex, its near
// face once more: the near face is reached from the far sides on one
// vertex ("in": it leads into the near sector) and left towards them from
// another ("out": reached from the near sector), so no route goes from one
// far sector through the door and straight out into the other (J1 -> D1 ->
// C2 is O2's way, not a crossing of D1 twice).
struct SideVertices {
  std::vector<std::uint32_t> first;               // per gateway, and one past the last
  std::vector<std::pair<std::size_t, int>> side;  // per gateway-side vertex: (gateway, side)
  explicit SideVertices(const TopologicalMap& m) {
    for (std::size_t g = 0; g < m.gateways().size(); ++g) {
      first.push_back(static_cast<std::uint32_t>(side.size()));
      for (std::size_t k = 0; k < m.gateways()[g].sides.size(); ++k) side.emplace_back(g, static_cast<int>(k));
      if (m.gateways()[g].sides.size() == 3) side.emplace_back(g, 0);  // the near face, "out"
    }
    first.push_back(static_cast<std::uint32_t>(side.size()));
  }
  std::uint32_t count() const { return first.back(); }
  // Side s of gateway g where a route arrives in s's sector (from the crossing).
  std::uint32_t in(std::size_t g, int s) const { return first[g] + static_cast<std::uint32_t>(s); }
  // Side s of gateway g where a route leaves s's sector (to the crossing).
  std::uint32_t out(std::size_t g, int s) const {
    return s == 0 && first[g + 1] - first[g] == 4 ? first[g] + 3 : in(g, s);
  }
  // The gateway whose crossing the edge u -> v is, if it is one.
  std::optional<std::size_t> crossing(const TopologicalMap& m, std::uint32_t u, std::uint32_t v) const {
    if (u >= count() || v >= count() || side[u].first != side[v].first) return std::nullopt;
    const std::size_t g = side[u].first;
    if (!m.gateways()[g].crosses(side[u].second, side[v].second)) return std::nullopt;
    return g;
  }
};

}  // namespace

Result<Location> pose_location(const TopologicalMap& map, std::string_view sector, const Pose2& pose) {
  const auto s = map.find_sector(sector);
  if (!s)
    return error(PlanError::Code::kUnknownLocation, "no sector '" + std::string(sector) + "' in the map");
  if (!point_in_polygon(pose.position(), map.sectors()[*s].outline)) {
    std::ostringstream msg;
    msg << "pose (" << pose.x << ", " << pose.y << ") lies outside sector " << sector;
    return error(PlanError::Code::kUnknownLocation, msg.str());
  }
  std::ostringstream id;
  id << sector << '@' << pose.x << ',' << pose.y;
  return Location{id.str(), *s, pose};
}

Result<Location> resolve_location(const TopologicalMap& map, std::string_view request) {
  const std::string req(request);
  if (const auto at = request.find('@'); at != std::string_view::npos) {
    const std::string_view sector = request.substr(0, at);
    std::vector<double> values;
    bool valid = true;
    std::string_view rest = request.substr(at + 1);
    for (std::size_t part = 0; valid; ++part) {
      const auto comma = rest.find(',');
      const auto v = parse_number(rest.substr(0, comma));
      valid = v.has_value() && part < 3;
      if (valid) values.push_back(*v);
      if (comma == std::string_view::npos) break;
      rest = rest.substr(comma + 1);
    }
    if (!valid || values.size() < 2) {
      return error(PlanError::Code::kUnknownLocation,
                   "bad pose request '" + req + "': expected SECTOR@x,y or SECTOR@x,y,theta_deg");
    }
    const Pose2 pose{values[0], values[1],
                     values.size() == 3 ? geometry::wrap_angle(geometry::deg2rad(values[2])) : 0.0};
    auto loc = pose_location(map, sector, pose);
    if (loc) loc.value().id = req;
    return loc;
  }
  if (const auto slash = request.find('/'); slash != std::string_view::npos) {
    const std::string sector(request.substr(0, slash));
    const std::string place(request.substr(slash + 1));
    const auto s = map.find_sector(sector);
    if (!s)
      return error(PlanError::Code::kUnknownLocation,
                   "unknown place '" + req + "': no sector '" + sector + "'");
    const auto p = map.find_place(place);
    if (!p)
      return error(PlanError::Code::kUnknownLocation,
                   "unknown place '" + req + "': no place '" + place + "'");
    const Place& pl = map.places()[*p];
    if (pl.sector != *s) {
      return error(PlanError::Code::kUnknownLocation, "unknown place '" + req + "': " + place +
                                                          " is in sector " + map.sectors()[pl.sector].id +
                                                          ", not " + sector);
    }
    return Location{pl.id, pl.sector, pl.pose};
  }
  if (const auto p = map.find_place(request)) {
    const Place& pl = map.places()[*p];
    return Location{pl.id, pl.sector, pl.pose};
  }
  if (const auto s = map.find_sector(request)) {
    const Sector& sec = map.sectors()[*s];
    if (sec.default_place) {
      const Place& pl = map.places()[*sec.default_place];
      return Location{pl.id, pl.sector, pl.pose};
    }
    const Vec2 c = centroid(sec.outline);
    return Location{sec.id, *s, Pose2{c.x, c.y, 0.0}};
  }
  if (map.find_gateway(request)) {
    return error(PlanError::Code::kUnknownLocation, "'" + req + "' is a gateway, not a place or a sector");
  }
  return error(PlanError::Code::kUnknownLocation,
               "unknown place '" + req + "': no place or sector of that id");
}

EuclideanCost::EuclideanCost(double door_penalty_m) : door_penalty_m_(door_penalty_m) {
  if (!(door_penalty_m >= 0.0)) throw std::invalid_argument("EuclideanCost: door_penalty_m must be >= 0");
}

TopologicalPlanner::TopologicalPlanner(std::shared_ptr<const TopologicalMap> map, PlanGeometry geometry,
                                       std::shared_ptr<const EdgeCostModel> costs)
    : map_(std::move(map)), geometry_(geometry), costs_(std::move(costs)) {
  if (!map_) throw std::invalid_argument("TopologicalPlanner: no map");
  if (!costs_) throw std::invalid_argument("TopologicalPlanner: no cost model");
  if (!(geometry_.approach_m >= 0.0) || !(geometry_.close_m >= 0.0) || !(geometry_.clear_m >= 0.0)) {
    throw std::invalid_argument("TopologicalPlanner: approach_m, close_m and clear_m must be >= 0");
  }
}

std::optional<TopologicalPlanner::Route> TopologicalPlanner::search(const Location& from, const Location& to,
                                                                    const std::vector<bool>& closed) const {
  const TopologicalMap& m = *map_;
  const SideVertices vertices(m);
  const VertexId start = vertices.count();
  const VertexId goal = start + 1;

  std::vector<WeightedEdge> edges;
  for (std::size_t s = 0; s < m.sectors().size(); ++s) {
    const Sector& sec = m.sectors()[s];
    for (const std::size_t ga : sec.gateways) {
      const int sa = *m.gateways()[ga].side_in(s);
      const Vec2 pa = m.gateways()[ga].sides[static_cast<std::size_t>(sa)].pose.position();
      for (const std::size_t gb : sec.gateways) {
        if (gb == ga) continue;
        const int sb = *m.gateways()[gb].side_in(s);
        const Vec2 pb = m.gateways()[gb].sides[static_cast<std::size_t>(sb)].pose.position();
        edges.push_back({vertices.in(ga, sa), vertices.out(gb, sb), costs_->in_sector(sec, pa, pb)});
      }
      if (s == from.sector)
        edges.push_back({start, vertices.out(ga, sa), costs_->in_sector(sec, from.pose.position(), pa)});
      if (s == to.sector)
        edges.push_back({vertices.in(ga, sa), goal, costs_->in_sector(sec, pa, to.pose.position())});
    }
  }
  if (from.sector == to.sector) {
    edges.push_back(
        {start, goal, costs_->in_sector(m.sectors()[from.sector], from.pose.position(), to.pose.position())});
  }
  for (std::size_t g = 0; g < m.gateways().size(); ++g) {
    if (closed[g]) continue;
    const double w = costs_->crossing(m.gateways()[g]);
    const auto n = static_cast<int>(m.gateways()[g].sides.size());
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) {
        if (m.gateways()[g].crosses(a, b)) edges.push_back({vertices.out(g, a), vertices.in(g, b), w});
      }
    }
  }

  const CsrGraph graph(goal + 1, edges);
  Dijkstra dijkstra(graph);
  if (!dijkstra.run(start, goal)) return std::nullopt;
  Route route;
  route.vertices = dijkstra.path_to(goal);
  for (std::size_t i = 0; i + 1 < route.vertices.size(); ++i) {
    route.costs.push_back(dijkstra.distance(route.vertices[i + 1]) - dijkstra.distance(route.vertices[i]));
  }
  route.total = dijkstra.distance(goal);
  return route;
}

Plan TopologicalPlanner::build_plan(const Route& route, const Location& from, const Location& to) const {
  const TopologicalMap& m = *map_;
  const SideVertices vertices(m);
  Plan plan;
  plan.total_cost_m = route.total;
  std::size_t sector = from.sector;
  double acc = 0.0;
  auto sector_step = [&](const Pose2& target) {
    const Sector& s = m.sectors()[sector];
    plan.steps.push_back({sector_action(s.kind), s.id, sector, target, acc});
    acc = 0.0;
  };
  for (std::size_t i = 0; i + 1 < route.vertices.size(); ++i) {
    const VertexId u = route.vertices[i];
    const VertexId v = route.vertices[i + 1];
    const auto crossing = vertices.crossing(m, u, v);
    if (!crossing) {
      acc += route.costs[i];
      continue;
    }
    const Gateway& g = m.gateways()[*crossing];
    const GatewaySide& here = g.sides[static_cast<std::size_t>(vertices.side[u].second)];
    const GatewaySide& there = g.sides[static_cast<std::size_t>(vertices.side[v].second)];
    assert(here.sector == sector);
    if (g.kind == GatewayKind::kDoor) {
      sector_step(in_front_of(here.pose, geometry_.approach_m));
      plan.steps.push_back(
          {Action::kGetCloseTo, g.id, sector, in_front_of(here.pose, geometry_.close_m), 0.0});
      plan.steps.push_back(
          {Action::kCross, g.id, there.sector, past(there.pose, geometry_.clear_m), route.costs[i]});
    } else {
      // An opening is passed without steps of its own: the sector step ends on it.
      sector_step(in_front_of(here.pose, 0.0));
      acc = route.costs[i];
    }
    sector = there.sector;
  }
  assert(sector == to.sector);
  const Vec2 back = to.pose.position() - geometry_.approach_m * geometry::heading(to.pose.theta);
  const bool back_inside = point_in_polygon(back, m.sectors()[sector].outline);
  sector_step(back_inside ? Pose2{back.x, back.y, to.pose.theta} : to.pose);
  plan.steps.push_back({Action::kGetCloseTo, to.id, sector, to.pose, 0.0});
  return plan;
}

Result<Plan> TopologicalPlanner::plan(const Location& from, const Location& to,
                                      const std::vector<std::string>& blocked) const {
  const TopologicalMap& m = *map_;
  std::vector<bool> closed(m.gateways().size(), false);
  for (std::size_t g = 0; g < m.gateways().size(); ++g) closed[g] = !m.gateways()[g].open;
  for (const std::string& id : blocked) {
    const auto g = m.find_gateway(id);
    if (!g)
      return error(PlanError::Code::kUnknownGateway, "cannot block '" + id + "': no gateway of that id");
    closed[*g] = true;
  }
  std::vector<std::string> closed_ids;
  for (std::size_t g = 0; g < closed.size(); ++g) {
    if (closed[g]) closed_ids.push_back(m.gateways()[g].id);
  }

  if (const auto route = search(from, to, closed)) {
    Plan p = build_plan(*route, from, to);
    p.blocked_gateways = closed_ids;
    return p;
  }

  const std::string what = "no route from " + from.id + " (sector " + m.sectors()[from.sector].id + ") to " +
                           to.id + " (sector " + m.sectors()[to.sector].id + "): ";
  if (const auto open_route = search(from, to, std::vector<bool>(closed.size(), false))) {
    std::string on_route;
    const SideVertices vertices(m);
    for (std::size_t i = 0; i + 1 < open_route->vertices.size(); ++i) {
      const auto g = vertices.crossing(m, open_route->vertices[i], open_route->vertices[i + 1]);
      if (g && closed[*g]) on_route += (on_route.empty() ? "" : ", ") + m.gateways()[*g].id;
    }
    std::string all;
    for (const auto& id : closed_ids) all += (all.empty() ? "" : ", ") + id;
    return error(PlanError::Code::kNoRoute, what + "every route crosses a blocked gateway (blocked: " + all +
                                                "; the shortest route would cross " + on_route + ")");
  }
  return error(PlanError::Code::kNoRoute, what + "no chain of gateways connects sector " +
                                              m.sectors()[from.sector].id + " to sector " +
                                              m.sectors()[to.sector].id);
}

Result<Plan> TopologicalPlanner::plan(std::string_view from, std::string_view to,
                                      const std::vector<std::string>& blocked) const {
  auto a = resolve_location(*map_, from);
  if (!a) return a.error();
  auto b = resolve_location(*map_, to);
  if (!b) return b.error();
  return plan(a.value(), b.value(), blocked);
}

}  // namespace fzm::planner
