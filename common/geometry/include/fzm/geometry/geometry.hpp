#pragma once
/// @file
/// The whole plane-geometry library (no DDS, no Eigen): include the
/// narrower headers where one is enough.

#include "fzm/geometry/angle.hpp"
#include "fzm/geometry/polygon.hpp"
#include "fzm/geometry/pose2.hpp"
#include "fzm/geometry/vec2.hpp"
