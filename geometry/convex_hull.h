// convex_hull: the convex hull of points in a plane (Andrew's monotone chain).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace feasiflow::geometry {

// Input: points (any order, repeats allowed). Output: the hull's corners, counter-clockwise,
// without collinear points; fewer than three points come back as given.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> points);

}  // namespace feasiflow::geometry
