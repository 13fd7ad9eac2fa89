#pragma once
// A mission figure like the chapter's Fig. 10: the world's bodies, the
// topological map's sectors (placed by their informative `frame`), the
// planned route (each plan's step targets) and the path driven. No DDS.

#include <map>
#include <string>
#include <vector>

#include "fzm/geometry/pose2.hpp"

namespace fzm::planner::figure {

using geometry::Pose2;
using geometry::Vec2;

struct Box {
  Pose2 pose;  ///< world frame
  double size_x = 0.0, size_y = 0.0, radius = 0.0;
  bool circle = false;
  bool wall = false;
  bool door = false;  ///< a closed door leaf
};

struct Scene {
  std::string title;
  std::vector<std::vector<Vec2>> sectors;  ///< outlines, world frame
  std::vector<std::pair<std::string, Vec2>> labels;
  std::vector<Box> bodies;
  std::map<std::string, std::vector<std::vector<Vec2>>> routes;  ///< robot -> one polyline per plan revision
  std::map<std::string, std::vector<Vec2>> paths;                ///< robot -> path driven
};

/// Writes a PNG; false (and `error`) when it cannot.
bool write_png(const Scene& scene, const std::string& file, std::string& error);

}  // namespace fzm::planner::figure
