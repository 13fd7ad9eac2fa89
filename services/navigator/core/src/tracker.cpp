#include "fzm/navigator/tracker.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace fzm::navigator {

namespace {

using Eigen::Matrix2d;
using Eigen::Matrix4d;
using Eigen::Vector2d;

constexpr double kInf = std::numeric_limits<double>::infinity();

void require(bool ok, const char* field) {
  if (!ok) throw std::invalid_argument(std::string("TrackerParams.") + field + " out of range");
}

// Earlier time to collision first, then smaller predicted and present
// clearance, then lower id: a total order, so the choice is deterministic.
bool sooner(const Threat& a, const Threat& b) noexcept {
  if (!b.found) return a.found;
  if (!a.found) return false;
  if (a.time_to_collision_s != b.time_to_collision_s) return a.time_to_collision_s < b.time_to_collision_s;
  if (a.predicted_distance_m != b.predicted_distance_m)
    return a.predicted_distance_m < b.predicted_distance_m;
  if (a.distance_m != b.distance_m) return a.distance_m < b.distance_m;
  return a.id < b.id;
}

}  // namespace

Threat assess_point(const RobotMotion& robot, const Vector2d& p, const Vector2d& v,
                    double horizon_s) noexcept {
  Threat t;
  t.found = true;
  t.position = p;
  t.velocity = v;
  const Vector2d rel = p - Vector2d(robot.x_m, robot.y_m);
  const Vector2d w = v - Vector2d(robot.vx_mps, robot.vy_mps);
  const double r = robot.radius_m;
  const double d0 = rel.norm();
  t.distance_m = std::max(0.0, d0 - r);
  const double a = w.squaredNorm();
  const double horizon = std::max(0.0, horizon_s);
  const double t_star = a > 0.0 ? std::clamp(-rel.dot(w) / a, 0.0, horizon) : 0.0;
  t.predicted_distance_m = std::max(0.0, (rel + t_star * w).norm() - r);
  if (d0 <= r) {
    t.time_to_collision_s = 0.0;
  } else if (a > 0.0) {
    // |rel + w t| = r: a t^2 + b t + c = 0 with c > 0; the earlier root is
    // the first contact (both roots are negative when moving apart).
    const double b = 2.0 * rel.dot(w);
    const double c = rel.squaredNorm() - r * r;
    const double disc = b * b - 4.0 * a * c;
    if (disc >= 0.0) {
      const double t1 = (-b - std::sqrt(disc)) / (2.0 * a);
      if (t1 >= 0.0 && t1 <= horizon) t.time_to_collision_s = t1;
    }
  }
  return t;
}

Tracker::Tracker(const TrackerParams& p) : params_(p) {
  auto pos = [](double x) { return std::isfinite(x) && x > 0.0; };
  auto nonneg = [](double x) { return std::isfinite(x) && x >= 0.0; };
  require(nonneg(p.ring_radius_m), "ring_radius_m");
  require(pos(p.max_range_m), "max_range_m");
  require(nonneg(p.cluster_gap_m), "cluster_gap_m");
  require(nonneg(p.cluster_arc_factor), "cluster_arc_factor");
  require(pos(p.jump_m), "jump_m");
  require(pos(p.max_object_extent_m), "max_object_extent_m");
  require(nonneg(p.foreground_margin_m), "foreground_margin_m");
  require(nonneg(p.line_tolerance_m), "line_tolerance_m");
  require(pos(p.accel_sigma_mps2), "accel_sigma_mps2");
  require(pos(p.range_sigma_m), "range_sigma_m");
  require(nonneg(p.cross_beam_factor), "cross_beam_factor");
  require(pos(p.initial_speed_sigma_mps), "initial_speed_sigma_mps");
  require(pos(p.gate_chi2), "gate_chi2");
  require(pos(p.gate_max_m), "gate_max_m");
  require(p.confirm_hits >= 1, "confirm_hits");
  require(p.max_visible_misses >= 1, "max_visible_misses");
  require(nonneg(p.max_coast_s), "max_coast_s");
  require(nonneg(p.tentative_coast_s), "tentative_coast_s");
  require(pos(p.body_radius_m), "body_radius_m");
  require(nonneg(p.moving_speed_mps), "moving_speed_mps");
  require(nonneg(p.moving_sigmas), "moving_sigmas");
  require(nonneg(p.moving_displacement_m), "moving_displacement_m");
  require(nonneg(p.free_space_radius_m), "free_space_radius_m");
  require(nonneg(p.free_space_margin_m), "free_space_margin_m");
  require(nonneg(p.free_space_view), "free_space_view");
  require(p.approach_hits >= 1, "approach_hits");
  require(p.approach_max_hits >= p.approach_hits, "approach_max_hits");
  require(nonneg(p.approach_mean_speed_mps), "approach_mean_speed_mps");
  require(nonneg(p.approach_speed_mps), "approach_speed_mps");
  require(nonneg(p.approach_sigmas), "approach_sigmas");
  require(nonneg(p.approach_range_m), "approach_range_m");
  require(nonneg(p.horizon_s), "horizon_s");
  require(p.max_tracks >= 1, "max_tracks");
  require(p.max_beams >= 1, "max_beams");
  tracks_.reserve(p.max_tracks);
  clusters_.reserve(p.max_beams);
  points_.reserve(p.max_beams);
  point_used_.reserve(p.max_beams);
  pairs_.reserve(p.max_tracks * p.max_beams);
}

void Tracker::reset() noexcept {
  tracks_.clear();
  clusters_.clear();
  points_.clear();
  point_used_.clear();
  have_time_ = false;
  next_id_ = 1;
  refused_ = 0;
}

const Track* Tracker::find(std::uint32_t id) const noexcept {
  for (const Track& t : tracks_)
    if (t.id == id) return &t;
  return nullptr;
}

void Tracker::update(const ScanView& scan, double x_m, double y_m, double heading_rad,
                     double time_s) noexcept {
  if (check_scan(scan) != ScanProblem::kNone || !std::isfinite(time_s)) return;
  const double dt = have_time_ && time_s > last_time_s_ ? time_s - last_time_s_ : 0.0;
  if (!have_time_ || time_s > last_time_s_) last_time_s_ = time_s;
  have_time_ = true;
  predict(dt);
  cluster_scan(scan, x_m, y_m, heading_rad);
  associate();
  handle_misses(scan, time_s);
  birth(time_s);
  // Free-space evidence against a reference seen from (nearly) here.
  auto same_view = [&](const Track& t) {
    return (t.reference_sensor - sensor_).norm() <= params_.free_space_view * t.reference_reach_m;
  };
  for (const Cluster& c : clusters_) {
    if (c.track < 0) continue;
    Track& t = tracks_[static_cast<std::size_t>(c.track)];
    if (!same_view(t)) {
      set_reference(t, c);
    } else if (!t.free_space_evidence) {
      t.free_space_evidence = free_space_evidence(t, &c);
    }
  }
  for (Track& t : tracks_)
    if (!t.updated && !t.free_space_evidence && same_view(t))
      t.free_space_evidence = free_space_evidence(t, nullptr);
  classify();
  // Returns explained by a moving track are that track's, not structure's.
  point_used_.assign(points_.size(), 0);
  const std::size_t n = points_.size();
  for (const Cluster& c : clusters_) {
    if (c.track < 0 || !tracks_[static_cast<std::size_t>(c.track)].moving) continue;
    for (std::size_t k = 0; k < c.beams; ++k) point_used_[(c.first_beam + k) % n] = 1;
  }
}

void Tracker::predict(double dt) noexcept {
  if (dt <= 0.0) return;
  Matrix4d f = Matrix4d::Identity();
  f(0, 2) = f(1, 3) = dt;
  // Continuous white acceleration, discretised (Bar-Shalom's CV model).
  const double q = params_.accel_sigma_mps2 * params_.accel_sigma_mps2;
  const double q11 = q * dt * dt * dt / 3.0, q12 = q * dt * dt / 2.0, q22 = q * dt;
  Matrix4d qm = Matrix4d::Zero();
  qm(0, 0) = qm(1, 1) = q11;
  qm(0, 2) = qm(2, 0) = qm(1, 3) = qm(3, 1) = q12;
  qm(2, 2) = qm(3, 3) = q22;
  for (Track& t : tracks_) {
    t.position += dt * t.velocity;
    t.covariance = f * t.covariance * f.transpose() + qm;
  }
}

void Tracker::cluster_scan(const ScanView& scan, double x_m, double y_m, double heading_rad) noexcept {
  const std::size_t n = scan.ranges_m.size();
  const double ring = params_.ring_radius_m;
  sensor_ = Vector2d(x_m, y_m);
  angle_increment_ = std::abs(scan.angle_increment_rad);
  points_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    Point& pt = points_[i];
    pt.angle = scan.beam_angle_rad(i, heading_rad);
    pt.range = usable_range(scan.ranges_m[i], scan.range_min_m);
    pt.valid = std::isfinite(pt.range) && pt.range <= params_.max_range_m;
    pt.u = Vector2d(std::cos(pt.angle), std::sin(pt.angle));
    pt.p = sensor_ + (ring + (pt.valid ? pt.range : 0.0)) * pt.u;
  }
  const bool closed = n > 2 && std::abs(static_cast<double>(n) * angle_increment_ - 2.0 * std::numbers::pi) <
                                   0.5 * angle_increment_;
  auto next = [&](std::size_t i) { return i + 1 == n ? 0 : i + 1; };
  auto prev = [&](std::size_t i) { return i == 0 ? n - 1 : i - 1; };
  auto has_prev = [&](std::size_t i) { return closed || i > 0; };
  auto has_next = [&](std::size_t i) { return closed || i + 1 < n; };
  // Whether beam i's return and beam j's (its successor) are one surface.
  auto joined = [&](std::size_t i, std::size_t j) {
    const Point& a = points_[i];
    const Point& b = points_[j];
    if (!a.valid || !b.valid || std::abs(a.range - b.range) > params_.jump_m) return false;
    const double arc = (ring + std::min(a.range, b.range)) * angle_increment_;
    return (a.p - b.p).norm() <= std::max(params_.cluster_gap_m, params_.cluster_arc_factor * arc);
  };

  clusters_.clear();
  if (n == 0) return;
  // Start at a break so that a cluster across the ring's seam stays whole.
  std::size_t start = 0;
  if (closed) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!joined(prev(i), i)) {
        start = i;
        break;
      }
    }
  }
  bool open = false;
  std::size_t last = 0;
  Vector2d sum = Vector2d::Zero();
  auto close = [&]() {
    if (!open) return;
    Cluster& c = clusters_.back();
    c.centroid = sum / static_cast<double>(c.beams);
    c.extent_m = (points_[c.first_beam].p - points_[last].p).norm();
    open = false;
  };
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = (start + k) % n;
    const Point& pt = points_[i];
    if (!pt.valid) {
      close();
      continue;
    }
    if (open && has_prev(i) && prev(i) == last && joined(last, i)) {
      Cluster& c = clusters_.back();
      ++c.beams;
      if (pt.range < c.range_m) {
        c.range_m = pt.range;
        c.nearest_beam = i;
        c.nearest_beam = i;
      }
      sum += pt.p;
      last = i;
      continue;
    }
    close();
    Cluster c;
    c.first_beam = i;
    c.beams = 1;
    c.range_m = pt.range;
    c.nearest_beam = i;
    clusters_.push_back(c);
    sum = pt.p;
    last = i;
    open = true;
  }
  close();

  // Candidates: small, standing out against both neighbours, not a piece of
  // a longer straight surface.
  for (Cluster& c : clusters_) {
    if (c.extent_m > params_.max_object_extent_m || c.beams >= n) continue;
    const std::size_t first = c.first_beam, end = (c.first_beam + c.beams - 1) % n;
    if (!has_prev(first) || !has_next(end)) continue;
    const Vector2d a = points_[first].p, b = points_[end].p;
    const Vector2d dir = (b - a).normalized();
    auto stands_out = [&](std::size_t nb, std::size_t edge) {
      const double r = usable_range(scan.ranges_m[nb], scan.range_min_m);
      if (std::isnan(r)) return false;  // no reading: unknown background
      if (!(r <= params_.max_range_m)) return true;
      if (c.beams >= 2) {
        const Vector2d d = points_[nb].p - a;
        if (std::abs(d.x() * dir.y() - d.y() * dir.x()) <= params_.line_tolerance_m) return false;
      }
      return r > points_[edge].range + params_.foreground_margin_m;
    };
    c.candidate = stands_out(prev(first), first) && stands_out(next(end), end);
  }
}

Eigen::Matrix2d Tracker::measurement_noise(const Cluster& c) const noexcept {
  // Along the line of sight: the range noise; across it: a fraction of the
  // arc between beams (where between two beams the body's edge lies).
  const Vector2d los = c.centroid - sensor_;
  const double dist = los.norm();
  const Vector2d u = dist > 0.0 ? Vector2d(los / dist) : Vector2d(1.0, 0.0);
  const double sr = params_.range_sigma_m;
  const double st = std::max(sr, params_.cross_beam_factor * dist * angle_increment_);
  Matrix2d rot;
  rot << u.x(), -u.y(), u.y(), u.x();
  return rot * Eigen::DiagonalMatrix<double, 2>(sr * sr, st * st) * rot.transpose();
}

double Tracker::size_bound(const Cluster& c) const noexcept {
  const double arc = (params_.ring_radius_m + c.range_m) * angle_increment_;
  return std::min(params_.max_object_extent_m, c.extent_m + 2.0 * arc);
}

void Tracker::associate() noexcept {
  pairs_.clear();
  for (std::size_t ti = 0; ti < tracks_.size(); ++ti) {
    Track& t = tracks_[ti];
    t.updated = false;
    for (std::size_t ci = 0; ci < clusters_.size(); ++ci) {
      const Cluster& c = clusters_[ci];
      if (!c.candidate) continue;
      const Vector2d nu = c.centroid - t.position;
      if (nu.norm() > params_.gate_max_m) continue;
      const Matrix2d s = t.covariance.topLeftCorner<2, 2>() + measurement_noise(c);
      const double d2 = nu.dot(s.inverse() * nu);
      if (!(d2 <= params_.gate_chi2)) continue;
      if (pairs_.size() < pairs_.capacity())
        pairs_.push_back({d2, static_cast<std::uint32_t>(ti), static_cast<std::uint32_t>(ci)});
    }
  }
  // Global nearest neighbour, greedy: the closest pair first, each track
  // and cluster used once. Ties broken by indices (deterministic).
  std::sort(pairs_.begin(), pairs_.end(), [](const Pair& a, const Pair& b) {
    if (a.cost != b.cost) return a.cost < b.cost;
    if (a.track != b.track) return a.track < b.track;
    return a.cluster < b.cluster;
  });
  for (const Pair& pr : pairs_) {
    Track& t = tracks_[pr.track];
    Cluster& c = clusters_[pr.cluster];
    if (t.updated || c.track >= 0) continue;
    correct(t, c);
    c.track = static_cast<std::int32_t>(pr.track);
  }
}

void Tracker::correct(Track& t, const Cluster& c) noexcept {
  Eigen::Matrix<double, 2, 4> h = Eigen::Matrix<double, 2, 4>::Zero();
  h(0, 0) = h(1, 1) = 1.0;
  const Matrix2d r = measurement_noise(c);
  const Matrix2d s = h * t.covariance * h.transpose() + r;
  const Eigen::Matrix<double, 4, 2> k = t.covariance * h.transpose() * s.inverse();
  Eigen::Vector4d x;
  x << t.position, t.velocity;
  x += k * (c.centroid - t.position);
  t.position = x.head<2>();
  t.velocity = x.tail<2>();
  // Joseph form: stays symmetric and positive definite.
  const Matrix4d ikh = Matrix4d::Identity() - k * h;
  t.covariance = ikh * t.covariance * ikh.transpose() + k * r * k.transpose();
  t.updated = true;
  ++t.hits;
  t.visible_misses = 0;
  t.last_seen_s = last_time_s_;
  t.size_bound_m = std::max(t.size_bound_m, size_bound(c));
  t.measured = c.centroid;
  if (t.hits >= params_.confirm_hits) t.confirmed = true;
}

void Tracker::handle_misses(const ScanView& scan, double time_s) noexcept {
  const std::size_t n = points_.size();
  const double ring = params_.ring_radius_m;
  const double body = params_.body_radius_m;
  auto seen_past = [&](const Track& t) {
    // A beam passing within body_radius of the prediction that returned
    // beyond it (or nothing): the track should have been seen there.
    const Vector2d rel = t.position - sensor_;
    const double s_pred = rel.norm();
    if (s_pred - body > ring + params_.max_range_m) return false;  // out of range: unobserved
    // Where beams are farther apart than the body is wide it may hide
    // between two of them: unobserved, not gone.
    if (s_pred * angle_increment_ > 2.0 * body) return false;
    // A return near the prediction (within the body and two sigmas): the
    // object may be there, joined to something else (not a candidate).
    const double sigma = std::sqrt(std::max(t.covariance(0, 0), t.covariance(1, 1)));
    const double near2 = (body + 2.0 * sigma) * (body + 2.0 * sigma);
    for (std::size_t i = 0; i < n; ++i)
      if (points_[i].valid && (points_[i].p - t.position).squaredNorm() <= near2) return false;
    for (std::size_t i = 0; i < n; ++i) {
      const double raw = usable_range(scan.ranges_m[i], scan.range_min_m);
      if (std::isnan(raw)) continue;
      const Vector2d& u = points_[i].u;
      const double along = rel.dot(u);
      if (along <= ring) continue;
      if (std::abs(rel.x() * u.y() - rel.y() * u.x()) > body) continue;
      if (ring + raw > along + body) return true;  // +inf passes
    }
    return false;
  };
  std::size_t out = 0;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track& t = tracks_[i];
    bool keep = true;
    if (!t.updated) {
      if (seen_past(t)) ++t.visible_misses;
      const int allowed = t.confirmed ? params_.max_visible_misses : 1;
      const double coast = t.confirmed ? params_.max_coast_s : params_.tentative_coast_s;
      keep = t.visible_misses < allowed && time_s - t.last_seen_s <= coast;
    }
    if (keep && !t.updated && !t.moving) {
      t.velocity.setZero();
      t.covariance.block<2, 2>(0, 2).setZero();
      t.covariance.block<2, 2>(2, 0).setZero();
      t.covariance.bottomRightCorner<2, 2>() =
          Matrix2d::Identity() * params_.initial_speed_sigma_mps * params_.initial_speed_sigma_mps;
    }
    if (keep) {
      if (out != i) {
        tracks_[out] = t;
        for (Cluster& c : clusters_)
          if (c.track == static_cast<std::int32_t>(i)) c.track = static_cast<std::int32_t>(out);
      }
      ++out;
    }
  }
  tracks_.resize(out);
}

void Tracker::birth(double time_s) noexcept {
  const double sv = params_.initial_speed_sigma_mps;
  for (Cluster& c : clusters_) {
    if (!c.candidate || c.track >= 0) continue;
    if (tracks_.size() >= params_.max_tracks) {
      ++refused_;
      continue;
    }
    Track t;
    t.id = next_id_++;
    t.position = c.centroid;
    t.birth_position = c.centroid;
    t.covariance = Matrix4d::Zero();
    t.covariance.topLeftCorner<2, 2>() = measurement_noise(c);
    t.covariance(2, 2) = t.covariance(3, 3) = sv * sv;
    t.updated = true;
    t.hits = 1;
    t.last_seen_s = time_s;
    t.born_s = time_s;
    t.size_bound_m = size_bound(c);
    t.measured = c.centroid;
    set_reference(t, c);
    t.confirmed = params_.confirm_hits <= 1;
    c.track = static_cast<std::int32_t>(tracks_.size());
    tracks_.push_back(t);
  }
}

void Tracker::classify() noexcept {
  for (Track& t : tracks_) {
    const double speed = t.velocity.norm();
    if (!t.confirmed || speed <= 0.0) {
      t.moving = false;
      continue;
    }
    const Vector2d u = t.velocity / speed;
    const double sigma = std::sqrt(std::max(0.0, u.dot(t.covariance.bottomRightCorner<2, 2>() * u)));
    const bool fast = speed > params_.moving_speed_mps && speed > params_.moving_sigmas * sigma;
    if (t.moving) {
      // Hysteresis: a mover stays one until clearly slower.
      t.moving = speed > 0.5 * params_.moving_speed_mps;
    } else {
      const double moved = (t.measured - t.birth_position).norm();
      const double bound = params_.moving_displacement_m + (t.free_space_evidence ? 0.0 : t.size_bound_m);
      t.moving = fast && moved > bound;
    }
  }
}

void Tracker::set_reference(Track& t, const Cluster& c) const noexcept {
  const Point& nb = points_[c.nearest_beam];
  t.reference_sensor = sensor_;
  t.reference_direction = nb.u;
  t.reference_reach_m = params_.ring_radius_m + nb.range;
}

bool Tracker::free_space_evidence(const Track& t, const Cluster* c) const noexcept {
  const double eps = params_.free_space_radius_m, margin = params_.free_space_margin_m;
  const double ring = params_.ring_radius_m;
  // Left: a beam now passes by its first return and sees beyond it.
  const Vector2d first = t.reference_sensor + t.reference_reach_m * t.reference_direction;
  const Vector2d rel = first - sensor_;
  for (const Point& pt : points_) {
    if (std::isnan(pt.range)) continue;
    const Vector2d& u = pt.u;
    const double along = rel.dot(u);
    if (along <= ring || std::abs(rel.x() * u.y() - rel.y() * u.x()) > eps) continue;
    if (ring + pt.range > along + margin) return true;  // +inf passes
  }
  // Entered: its nearest return now lies on the first scan's nearest beam,
  // short of where that beam's return was.
  if (c != nullptr) {
    const Vector2d q = points_[c->nearest_beam].p - t.reference_sensor;
    const double along = q.dot(t.reference_direction);
    const double off = std::abs(q.x() * t.reference_direction.y() - q.y() * t.reference_direction.x());
    if (off <= eps && along > ring && along < t.reference_reach_m - margin) return true;
  }
  return false;
}

Threat Tracker::nearest_moving(const RobotMotion& robot) const noexcept {
  Threat best;
  for (const Track& t : tracks_) {
    if (!t.confirmed || !t.moving) continue;
    Threat th = assess_point(robot, t.position, t.velocity, params_.horizon_s);
    th.moving = true;
    th.id = t.id;
    if (sooner(th, best)) best = th;
  }
  return best;
}

Threat Tracker::nearest_approaching(const RobotMotion& robot) const noexcept {
  Threat best;
  const Vector2d centre(robot.x_m, robot.y_m);
  for (const Track& t : tracks_) {
    if (t.moving || !t.updated || t.hits < params_.approach_hits || t.hits > params_.approach_max_hits)
      continue;
    const Vector2d to_robot = centre - t.position;
    const double d = to_robot.norm();
    if (!(d > 0.0)) continue;
    const Vector2d u = to_robot / d;
    const double closing = t.velocity.dot(u);
    const double sigma = std::sqrt(std::max(0.0, u.dot(t.covariance.bottomRightCorner<2, 2>() * u)));
    if (!(closing > params_.approach_speed_mps && closing > params_.approach_sigmas * sigma)) continue;
    // Closing over its life, measured, not only in the filter's velocity.
    const double came = (t.measured - t.birth_position).dot(u);
    if (params_.approach_mean_speed_mps > 0.0 &&
        !(came >= params_.approach_mean_speed_mps * (t.last_seen_s - t.born_s)))
      continue;
    Threat th = assess_point(robot, t.position, t.velocity, params_.horizon_s);
    if (!(th.distance_m <= params_.approach_range_m)) continue;
    th.id = t.id;
    if (sooner(th, best)) best = th;
  }
  return best;
}

Threat Tracker::nearest_threat(const RobotMotion& robot) const noexcept {
  Threat best = nearest_moving(robot);
  const Vector2d still = Vector2d::Zero();
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (!points_[i].valid || (i < point_used_.size() && point_used_[i])) continue;
    const Threat th = assess_point(robot, points_[i].p, still, params_.horizon_s);
    if (sooner(th, best)) best = th;
  }
  return best;
}

}  // namespace fzm::navigator
