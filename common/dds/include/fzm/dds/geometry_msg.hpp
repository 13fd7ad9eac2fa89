#pragma once
/// @file
/// The contract's plane types (fzm::msg::Point2D, Pose2D; SI units, radians,
/// REP-103) to and from the shared geometry (fzm::geometry), in one place for
/// every DDS edge: a field-for-field copy, no frame change.

#include "fzm/geometry/pose2.hpp"
#include "fzm/geometry/vec2.hpp"
#include "fzm/msg/common.h"

namespace fzm::dds {

inline msg::Point2D to_msg(geometry::Vec2 v) {
  msg::Point2D m;
  m.x_m(v.x);
  m.y_m(v.y);
  return m;
}

inline msg::Pose2D to_msg(const geometry::Pose2& p) {
  msg::Pose2D m;
  m.x_m(p.x);
  m.y_m(p.y);
  m.theta_rad(p.theta);
  return m;
}

inline geometry::Vec2 from_msg(const msg::Point2D& m) {
  return {m.x_m(), m.y_m()};
}

inline geometry::Pose2 from_msg(const msg::Pose2D& m) {
  return {m.x_m(), m.y_m(), m.theta_rad()};
}

}  // namespace fzm::dds
