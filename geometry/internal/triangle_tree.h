// Internal to geometry/: the CGAL AABB tree over a list of triangles, for closest points and rays.
// Plain double arithmetic: distances within a tolerance and visibility estimated over many rays
// need no exact predicates, and it is much faster. Only geometry's .cpp files include this header.
#pragma once

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <vector>

namespace feasiflow::geometry::internal {

using TreeKernel = CGAL::Simple_cartesian<double>;
using TreeTriangles = std::vector<TreeKernel::Triangle_3>;
using TreePrimitive = CGAL::AABB_triangle_primitive<TreeKernel, TreeTriangles::const_iterator>;
using TriangleTree = CGAL::AABB_tree<CGAL::AABB_traits<TreeKernel, TreePrimitive>>;

}  // namespace feasiflow::geometry::internal
