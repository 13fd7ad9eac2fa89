#pragma once
/// @file
/// Planar poses, also read as rigid transforms: the pose of frame B in frame
/// A is the transform T_ab that maps points given in B into A.

#include "fzm/geometry/angle.hpp"
#include "fzm/geometry/vec2.hpp"

namespace fzm::geometry {

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;  // rad, CCW from the parent frame's x axis

  Vec2 position() const { return {x, y}; }
  /// A point given in this pose's frame, in the parent frame (same as apply(*this, local)).
  Vec2 apply(Vec2 local) const { return position() + rotate(local, theta); }
  friend bool operator==(const Pose2&, const Pose2&) = default;
};

/// T_ab * p: maps a point given in frame b into frame a, where t = pose of b in a.
inline Vec2 apply(const Pose2& t, Vec2 p) {
  return t.apply(p);
}

/// Composition T_ac = T_ab * T_bc (heading wrapped to (-pi, pi]).
inline Pose2 compose(const Pose2& ab, const Pose2& bc) {
  const Vec2 p = apply(ab, bc.position());
  return {p.x, p.y, wrap_angle(ab.theta + bc.theta)};
}

/// Inverse T_ba of T_ab.
inline Pose2 inverse(const Pose2& ab) {
  const double c = std::cos(ab.theta);
  const double s = std::sin(ab.theta);
  return {-(c * ab.x + s * ab.y), s * ab.x - c * ab.y, wrap_angle(-ab.theta)};
}

}  // namespace fzm::geometry
