#pragma once
// Small polygon helpers for sector outlines (simple polygons, sector frame).

#include <span>

#include "fzm/planner/geometry.hpp"

namespace fzm::planner {

/// Signed area: positive when the vertices run counter-clockwise.
double signed_area(std::span<const Vec2> polygon);

/// True when p lies inside the polygon (even-odd rule; boundary points may go either way).
bool contains(std::span<const Vec2> polygon, Vec2 p);

/// Distance from p to the segment [a, b].
double distance_to_segment(Vec2 p, Vec2 a, Vec2 b);

/// Closest point to p on the segment [a, b].
Vec2 closest_on_segment(Vec2 p, Vec2 a, Vec2 b);

/// Distance from p to the polygon's boundary.
double distance_to_boundary(std::span<const Vec2> polygon, Vec2 p);

/// Centroid of the polygon's area (its vertex mean if the area is zero).
Vec2 centroid(std::span<const Vec2> polygon);

}  // namespace fzm::planner
