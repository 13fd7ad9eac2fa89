#include "fzm/sim/world_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <octomap/OcTree.h>

#include "fzm/geometry/eigen.hpp"

namespace fzm::sim {

namespace {

std::shared_ptr<fcl::CollisionGeometryd> make_geometry(const Shape& s) {
  switch (s.kind) {
    case ShapeKind::kBox:
      return std::make_shared<fcl::Boxd>(s.size_x_m, s.size_y_m, s.height_m);
    case ShapeKind::kCylinder:
      return std::make_shared<fcl::Cylinderd>(s.radius_m, s.height_m);
    case ShapeKind::kPolygon: {
      const int n = static_cast<int>(s.polygon.size());
      auto vertices = std::make_shared<std::vector<fcl::Vector3d>>();
      for (const auto& p : s.polygon) vertices->emplace_back(p.x, p.y, -0.5 * s.height_m);
      for (const auto& p : s.polygon) vertices->emplace_back(p.x, p.y, 0.5 * s.height_m);
      auto faces = std::make_shared<std::vector<int>>();
      faces->push_back(n);  // bottom, seen from below: clockwise from above
      for (int i = n - 1; i >= 0; --i) faces->push_back(i);
      faces->push_back(n);  // top
      for (int i = 0; i < n; ++i) faces->push_back(n + i);
      for (int i = 0; i < n; ++i) {  // sides, outward
        const int j = (i + 1) % n;
        faces->insert(faces->end(), {4, i, j, n + j, n + i});
      }
      return std::make_shared<fcl::Convexd>(vertices, n + 2, faces);
    }
  }
  throw std::logic_error("unknown shape");
}

// A segment from a to b at height z, as the transform of an FCL shape whose
// axis is its local x (boxes) or z (capsules).
fcl::Transform3d segment_transform(Vec2 a, Vec2 b, double z, bool axis_is_z) {
  const double angle = std::atan2(b.y - a.y, b.x - a.x);
  fcl::Transform3d t = fcl::Transform3d::Identity();
  Eigen::Matrix3d r = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  if (axis_is_z) r = r * Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  t.linear() = r;
  t.translation() = Eigen::Vector3d(0.5 * (a.x + b.x), 0.5 * (a.y + b.y), z);
  return t;
}

}  // namespace

struct WorldModel::Entry {
  Body body;
  std::unique_ptr<fcl::CollisionObjectd> object;
  std::vector<Vec2> outline;  // world footprint (boxes, polygons)
  bool in_tree = false;
};

// Two broad phases: bodies that never move (walls, furniture, doors) and
// bodies that move every step (moving obstacles, robots), so moving one
// rebalances only the small tree, once per step (FCL rebalances on every
// update call; moves are batched and flushed before the next query).
struct WorldModel::Fcl {
  fcl::DynamicAABBTreeCollisionManagerd fixed;
  fcl::DynamicAABBTreeCollisionManagerd moving;
  std::vector<fcl::CollisionObjectd*> pending;
  fcl::DistanceRequestd request{true, false};
  static bool is_moving(BodyKind k) { return k == BodyKind::kMovingObstacle || k == BodyKind::kRobot; }
  fcl::DynamicAABBTreeCollisionManagerd& of(BodyKind k) { return is_moving(k) ? moving : fixed; }
  void flush() {
    if (pending.empty()) return;
    std::sort(pending.begin(), pending.end());
    pending.erase(std::unique(pending.begin(), pending.end()), pending.end());
    moving.update(pending);
    pending.clear();
  }
  template <class F>
  void collide(fcl::CollisionObjectd* query, void* data, F callback) {
    flush();
    fixed.collide(query, data, callback);
    moving.collide(query, data, callback);
  }
};

WorldModel::WorldModel(double resolution_m, double octree_top_m)
    : resolution_m_(resolution_m), octree_top_m_(octree_top_m), fcl_(std::make_unique<Fcl>()) {
  fcl_->request.gjk_solver_type = fcl::GST_LIBCCD;
}

WorldModel::~WorldModel() = default;

void WorldModel::add(Body body) {
  if (entries_.count(body.name)) throw std::invalid_argument("body '" + body.name + "' exists already");
  auto e = std::make_unique<Entry>();
  e->body = std::move(body);
  e->object = std::make_unique<fcl::CollisionObjectd>(
      make_geometry(e->body.shape), geometry::to_isometry3(e->body.pose, 0.5 * e->body.shape.height_m));
  e->object->computeAABB();
  e->object->setUserData(e.get());
  e->outline = e->body.shape.outline(e->body.pose);
  fcl_->flush();
  fcl_->of(e->body.kind).registerObject(e->object.get());
  e->in_tree = true;
  if (e->body.static_geometry) octree_stale_ = true;
  order_.push_back(e.get());
  entries_.emplace(e->body.name, std::move(e));
  rebuild_dynamic_list();
}

bool WorldModel::remove(const std::string& name) {
  auto it = entries_.find(name);
  if (it == entries_.end()) return false;
  Entry* e = it->second.get();
  fcl_->flush();
  fcl_->of(e->body.kind).unregisterObject(e->object.get());
  if (e->body.static_geometry) octree_stale_ = true;
  order_.erase(std::find(order_.begin(), order_.end(), e));
  entries_.erase(it);
  rebuild_dynamic_list();
  return true;
}

bool WorldModel::move(const std::string& name, const Pose2& pose, Vec2 velocity) {
  auto it = entries_.find(name);
  if (it == entries_.end()) return false;
  Entry* e = it->second.get();
  e->body.pose = pose;
  e->body.velocity = velocity;
  if (e->body.static_geometry) {
    e->body.static_geometry = false;
    octree_stale_ = true;
    rebuild_dynamic_list();
  }
  e->object->setTransform(geometry::to_isometry3(pose, 0.5 * e->body.shape.height_m));
  e->object->computeAABB();
  if (Fcl::is_moving(e->body.kind)) {
    fcl_->pending.push_back(e->object.get());
  } else {
    fcl_->fixed.update(e->object.get());
  }
  if (!e->outline.empty()) e->outline = e->body.shape.outline(pose);
  return true;
}

const Body* WorldModel::find(const std::string& name) const {
  auto it = entries_.find(name);
  return it == entries_.end() ? nullptr : &it->second->body;
}

std::vector<const Body*> WorldModel::bodies() const {
  std::vector<const Body*> out;
  out.reserve(order_.size());
  for (const Entry* e : order_) out.push_back(&e->body);
  return out;
}

void WorldModel::rebuild_dynamic_list() {
  dynamic_.clear();
  for (Entry* e : order_) {
    if (!e->body.static_geometry) dynamic_.push_back(e);
  }
}

std::size_t WorldModel::octree_leaves() const {
  return octree_ ? octree_->getNumLeafNodes() : 0;
}

std::uint64_t WorldModel::octree_cost() const {
  std::uint64_t total = 0;
  for (const Entry* e : order_) {
    if (!e->body.static_geometry) continue;
    const std::uint64_t c = sim::octree_cost(e->body.shape, e->body.pose, resolution_m_, octree_top_m_);
    total = c > std::numeric_limits<std::uint64_t>::max() - total ? std::numeric_limits<std::uint64_t>::max()
                                                                  : total + c;
  }
  return total;
}

bool WorldModel::build_octree(std::stop_token stop) {
  if (!octree_stale_) return true;
  octree_.reset();
  if (octree_top_m_ <= 0.0) {
    octree_stale_ = false;
    return true;
  }
  // Bounded before it starts: the cost is known from the bodies' sizes, and
  // a world that passed no loader (a test, a tool) must not run for hours.
  if (const std::uint64_t cost = octree_cost(); cost > kMaxOctreeCost) {
    throw OctreeTooLarge("the OctoMap of the static bodies would cost " + std::to_string(cost) +
                         " voxel visits at resolution " + std::to_string(resolution_m_) + " m (at most " +
                         std::to_string(kMaxOctreeCost) + ")");
  }
  for (const Entry* e : order_) {
    if (e->body.static_geometry && !within_octree_reach(e->body.shape, e->body.pose, resolution_m_)) {
      throw OctreeTooLarge("body '" + e->body.name + "' reaches beyond the OctoMap (|x|, |y| < " +
                           std::to_string(octree_reach_m(resolution_m_)) + " m at this resolution)");
    }
  }
  auto tree = std::make_unique<octomap::OcTree>(resolution_m_);
  const double res = resolution_m_;
  for (const Entry* e : order_) {
    const Body& b = e->body;
    if (!b.static_geometry) continue;
    const double top = std::min(b.shape.height_m, octree_top_m_);
    // Voxel centres (i + 0.5) res over the footprint's bounding box, by
    // integer index: a loop that cannot stall (x += res did not advance
    // at 1e308) and visits what octree_cost() counted.
    const Bounds2 box = footprint_bounds(b.shape, b.pose);
    const double lo_x = box.lo_x, hi_x = box.hi_x, lo_y = box.lo_y, hi_y = box.hi_y;
    const auto i0 = static_cast<std::int64_t>(std::floor(lo_x / res));
    const auto i1 = static_cast<std::int64_t>(std::floor(hi_x / res));
    const auto j0 = static_cast<std::int64_t>(std::floor(lo_y / res));
    const auto j1 = static_cast<std::int64_t>(std::floor(hi_y / res));
    for (std::int64_t i = i0; i <= i1; ++i) {
      if (stop.stop_requested()) {
        octree_stale_ = true;  // still to be built
        return false;
      }
      const double x = (static_cast<double>(i) + 0.5) * res;
      for (std::int64_t j = j0; j <= j1; ++j) {
        const double y = (static_cast<double>(j) + 0.5) * res;
        bool inside = false;
        if (b.shape.kind == ShapeKind::kCylinder) {
          inside = std::hypot(x - b.pose.x, y - b.pose.y) <= b.shape.radius_m;
        } else {
          inside = point_in_polygon({x, y}, e->outline);
        }
        if (!inside) continue;
        for (double z = 0.5 * res; z < top; z += res) {
          tree->updateNode(tree->coordToKey(x, y, z), true, true);
        }
      }
    }
  }
  tree->updateInnerOccupancy();
  octree_ = std::move(tree);
  octree_stale_ = false;
  return true;
}

double WorldModel::cast(Vec2 origin, double z_m, double angle, double max_range_m,
                        const std::string& ignore) const {
  std::vector<double> out;
  cast_ring(origin, 0.0, z_m, angle, {0.0}, max_range_m, ignore, out);
  return out.front();
}

void WorldModel::cast_ring(Vec2 centre, double ring_radius_m, double z_m, double heading,
                           const std::vector<double>& angles, double max_range_m, const std::string& ignore,
                           std::vector<double>& out) const {
  out.assign(angles.size(), std::numeric_limits<double>::infinity());
  // Dynamic bodies that can be reached by some beam of this ring.
  const Entry* near[64];
  std::vector<const Entry*> near_more;
  std::size_t near_count = 0;
  const double reach = max_range_m + ring_radius_m;
  for (const Entry* e : dynamic_) {
    if (e->body.shape.height_m < z_m || e->body.name == ignore) continue;
    if (norm(e->body.pose.position() - centre) - e->body.shape.bounding_radius() > reach) continue;
    if (near_count < 64)
      near[near_count++] = e;
    else
      near_more.push_back(e);
  }
  for (std::size_t i = 0; i < angles.size(); ++i) {
    const double a = heading + angles[i];
    const Vec2 d{std::cos(a), std::sin(a)};
    const Vec2 o = centre + d * ring_radius_m;
    double best = std::numeric_limits<double>::infinity();
    if (octree_) {
      const octomap::point3d origin(static_cast<float>(o.x), static_cast<float>(o.y),
                                    static_cast<float>(z_m));
      const octomap::point3d dir(static_cast<float>(d.x), static_cast<float>(d.y), 0.0f);
      octomap::point3d end;
      if (octree_->castRay(origin, dir, end, true, max_range_m)) {
        if (octree_->coordToKey(origin) == octree_->coordToKey(end)) {
          best = 0.0;
        } else {
          octomap::point3d hit;
          const bool entered = octree_->getRayIntersection(origin, dir, end, hit, 0.0);
          best = entered ? static_cast<double>((hit - origin).norm())
                         : static_cast<double>((end - origin).norm()) - 0.5 * resolution_m_;
        }
      }
    }
    auto consider = [&](const Entry* e) {
      std::optional<double> t;
      if (e->body.shape.kind == ShapeKind::kCylinder) {
        t = ray_circle(o, d, e->body.pose.position(), e->body.shape.radius_m);
      } else {
        t = ray_polygon(o, d, e->outline);
      }
      if (t && *t < best) best = *t;
    };
    for (std::size_t k = 0; k < near_count; ++k) consider(near[k]);
    for (const Entry* e : near_more) consider(e);
    out[i] = best <= max_range_m ? best : std::numeric_limits<double>::infinity();
  }
}

namespace {

// Distance between two objects with nearest points, by GJK; when they
// overlap, the penetration depth comes from a contact query instead (FCL's
// signed-distance EPA can assert on deep, degenerate overlaps).
struct Distance {
  double value;  // < 0 when penetrating: minus the depth (0 if unknown)
  Vec2 on_first;
  Vec2 on_second;
};
Distance signed_distance(const fcl::CollisionObjectd* a, const fcl::CollisionObjectd* b,
                         const fcl::DistanceRequestd& request) {
  fcl::DistanceResultd result;
  fcl::distance(a, b, request, result);
  if (result.min_distance >= 0.0) {
    return {result.min_distance, geometry::from_eigen(result.nearest_points[0]),
            geometry::from_eigen(result.nearest_points[1])};
  }
  // Where they meet, failing better: the centre of their AABBs' overlap.
  const auto& ba = a->getAABB();
  const auto& bb = b->getAABB();
  const Vec2 mid{0.5 * (std::max(ba.min_.x(), bb.min_.x()) + std::min(ba.max_.x(), bb.max_.x())),
                 0.5 * (std::max(ba.min_.y(), bb.min_.y()) + std::min(ba.max_.y(), bb.max_.y()))};
  fcl::CollisionRequestd creq(1, true);
  fcl::CollisionResultd cres;
  try {
    if (fcl::collide(a, b, creq, cres) > 0 && cres.numContacts() > 0) {
      const auto& c = cres.getContact(0);
      // The contact's depth can be wild for deep overlaps; no overlap is
      // deeper than half the smaller body's footprint.
      const double bound = 0.5 * std::min({ba.max_.x() - ba.min_.x(), ba.max_.y() - ba.min_.y(),
                                           bb.max_.x() - bb.min_.x(), bb.max_.y() - bb.min_.y()});
      return {-std::min(std::abs(c.penetration_depth), bound), geometry::from_eigen(c.pos),
              geometry::from_eigen(c.pos)};
    }
  } catch (const std::exception&) {
    // depth unknown: touching
  }
  return {0.0, mid, mid};
}

struct ContactQuery {
  const fcl::CollisionObjectd* self;
  const fcl::DistanceRequestd* request;
  std::vector<Contact>* out;
};

bool contact_callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
  auto* q = static_cast<ContactQuery*>(data);
  fcl::CollisionObjectd* other = o1 == q->self ? o2 : o1;
  if (other == q->self) return false;
  const Distance d = signed_distance(q->self, other, *q->request);
  if (d.value < kContactTolerance_m) {
    const auto* body = static_cast<const Body*>(other->getUserData());
    q->out->push_back({body->name, d.value, (d.on_first + d.on_second) * 0.5});
  }
  return false;
}

struct LinkQuery {
  const fcl::CollisionObjectd* link;
  const fcl::CollisionObjectd* broad;
  const fcl::CollisionObjectd* left_box;
  const fcl::CollisionObjectd* right_box;
  const fcl::DistanceRequestd* request;
  Vec2 a;
  Vec2 u;
  double length;
  double horizon;
  LinkScan* out;
};

bool overlaps(const fcl::CollisionObjectd* a, const fcl::CollisionObjectd* b) {
  fcl::CollisionRequestd req;
  fcl::CollisionResultd res;
  return fcl::collide(a, b, req, res) > 0;
}

bool link_callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
  auto* q = static_cast<LinkQuery*>(data);
  fcl::CollisionObjectd* other = o1 == q->broad ? o2 : o1;
  fcl::DistanceResultd result;
  fcl::distance(q->link, other, *q->request, result);
  const double d = result.min_distance;
  if (d > q->horizon) return false;
  const auto* body = static_cast<const Body*>(other->getUserData());
  LinkScan& s = *q->out;
  const Vec2 p = geometry::from_eigen(result.nearest_points[1]);
  if (d < kContactTolerance_m)
    s.contacts.push_back({body->name, d, (geometry::from_eigen(result.nearest_points[0]) + p) * 0.5});
  const double clearance = std::max(d, 0.0);
  auto take = [&](bool left) {
    if (left) {
      if (!s.left_detected || -clearance > s.left_m || (-clearance == s.left_m && body->name < s.left_body)) {
        s.left_detected = true;
        s.left_m = -clearance;
        s.left_body = body->name;
      }
    } else if (!s.right_detected || clearance < s.right_m ||
               (clearance == s.right_m && body->name < s.right_body)) {
      s.right_detected = true;
      s.right_m = clearance;
      s.right_body = body->name;
    }
  };
  const double along = dot(p - q->a, q->u);
  if (d > 0.0 && along >= 0.0 && along <= q->length) {
    take(cross(q->u, p - q->a) > 0.0);  // fast path: the nearest point lies beside the link
    return false;
  }
  // Penetrating, or the nearest point is beyond an end of the link: the
  // obstacle counts on each side whose half of the scan area it overlaps.
  if (d <= 0.0) {
    const Vec2 c = body->pose.position();
    take(cross(q->u, c - q->a) > 0.0);
    return false;
  }
  if (overlaps(q->left_box, other)) take(true);
  if (overlaps(q->right_box, other)) take(false);
  return false;
}

}  // namespace

std::vector<Contact> WorldModel::contacts(const std::string& name) const {
  std::vector<Contact> out;
  auto it = entries_.find(name);
  if (it == entries_.end()) return out;
  ContactQuery q{it->second->object.get(), &fcl_->request, &out};
  fcl_->collide(it->second->object.get(), &q, contact_callback);
  std::sort(out.begin(), out.end(), [](const Contact& x, const Contact& y) { return x.body < y.body; });
  return out;
}

LinkScan WorldModel::link_scan(Vec2 a, Vec2 b, double radius_m, double z_m, double horizon_m) const {
  LinkScan s;
  const double length = norm(b - a);
  const Vec2 u = length > 0.0 ? (b - a) * (1.0 / length) : Vec2{1.0, 0.0};
  const Vec2 n{-u.y, u.x};
  const double reach = radius_m + horizon_m;
  fcl::CollisionObjectd link(std::make_shared<fcl::Capsuled>(radius_m, length),
                             segment_transform(a, b, z_m, true));
  const auto half = std::make_shared<fcl::Boxd>(length, reach, 2.0 * radius_m);
  fcl::CollisionObjectd left(half,
                             segment_transform(a + n * (0.5 * reach), b + n * (0.5 * reach), z_m, false));
  fcl::CollisionObjectd right(half,
                              segment_transform(a - n * (0.5 * reach), b - n * (0.5 * reach), z_m, false));
  for (auto* o : {&link, &left, &right}) o->computeAABB();
  // The broad phase runs on the scan box grown by the capsule's end caps.
  fcl::CollisionObjectd broad(std::make_shared<fcl::Boxd>(length + 2.0 * reach, 2.0 * reach, 2.0 * radius_m),
                              segment_transform(a, b, z_m, false));
  broad.computeAABB();
  LinkQuery q{&link, &broad, &left, &right, &fcl_->request, a, u, length, horizon_m, &s};
  fcl_->collide(&broad, &q, link_callback);
  if (!s.left_detected) s.left_m = -horizon_m;
  if (!s.right_detected) s.right_m = horizon_m;
  std::sort(s.contacts.begin(), s.contacts.end(),
            [](const Contact& x, const Contact& y) { return x.body < y.body; });
  return s;
}

}  // namespace fzm::sim
