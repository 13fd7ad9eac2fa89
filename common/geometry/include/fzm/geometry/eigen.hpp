#pragma once
/// @file
/// Conversions between the plane types and Eigen, for the code that hands
/// geometry to Eigen-based libraries (FCL in the simulator's world model).

#include <Eigen/Geometry>

#include "fzm/geometry/pose2.hpp"

namespace fzm::geometry {

inline Eigen::Vector2d to_eigen(Vec2 v) {
  return {v.x, v.y};
}
inline Vec2 from_eigen(const Eigen::Vector2d& v) {
  return {v.x(), v.y()};
}
/// The plane part of a 3-D point (z dropped).
inline Vec2 from_eigen(const Eigen::Vector3d& v) {
  return {v.x(), v.y()};
}

/// The pose as a 2-D rigid transform.
inline Eigen::Isometry2d to_eigen(const Pose2& p) {
  Eigen::Isometry2d t = Eigen::Isometry2d::Identity();
  t.linear() = Eigen::Rotation2Dd(p.theta).toRotationMatrix();
  t.translation() = Eigen::Vector2d(p.x, p.y);
  return t;
}

/// The pose lifted to 3-D at height z: a rotation about +z, then (x, y, z).
inline Eigen::Isometry3d to_isometry3(const Pose2& p, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(p.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.x, p.y, z);
  return t;
}

}  // namespace fzm::geometry
