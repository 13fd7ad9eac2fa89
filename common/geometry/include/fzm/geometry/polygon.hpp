#pragma once
/// @file
/// Segments, rays and simple polygons (vertices in order, closed implicitly:
/// the last vertex joins the first). The simulator's sensors and world
/// checks and the planner's sector outlines use the same functions.

#include <optional>
#include <span>

#include "fzm/geometry/vec2.hpp"

namespace fzm::geometry {

// --- segments --------------------------------------------------------------

/// Closest point to p on the segment [a, b] (a when the segment is a point).
Vec2 closest_on_segment(Vec2 p, Vec2 a, Vec2 b);
/// Distance from p to the segment [a, b].
double distance_to_segment(Vec2 p, Vec2 a, Vec2 b);

// --- rays (origin o, unit direction d) -------------------------------------

/// Distance along the ray to a circle, if it is hit at t >= 0. A ray
/// starting inside the circle hits at t = 0.
std::optional<double> ray_circle(Vec2 o, Vec2 d, Vec2 centre, double radius);
/// Distance along the ray to the segment [a, b], if hit at t >= 0. A ray
/// parallel to the segment misses it (at a polygon's corner the adjacent
/// edges decide).
std::optional<double> ray_segment(Vec2 o, Vec2 d, Vec2 a, Vec2 b);
/// Distance along the ray to the polygon's boundary; a ray starting inside
/// hits at t = 0.
std::optional<double> ray_polygon(Vec2 o, Vec2 d, std::span<const Vec2> polygon);

// --- polygons --------------------------------------------------------------

/// True when p lies inside the polygon (even-odd rule; points on the
/// boundary may go either way).
bool point_in_polygon(Vec2 p, std::span<const Vec2> polygon);
/// True when the polygon is convex and its vertices run counter-clockwise.
bool is_convex_ccw(std::span<const Vec2> polygon);
/// Signed area: positive when the vertices run counter-clockwise.
double signed_area(std::span<const Vec2> polygon);
/// Distance from p to the polygon's boundary (infinity for no vertices).
double distance_to_boundary(std::span<const Vec2> polygon, Vec2 p);
/// Centroid of the polygon's area (its vertex mean if the area is zero).
Vec2 centroid(std::span<const Vec2> polygon);

}  // namespace fzm::geometry
