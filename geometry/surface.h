// Surface: one face of a part with the measures the graph and the planner use — either planar
// (possibly several disconnected regions on one plane, such as the two strips of a slotted profile
// face) or a curved patch (connected facets of a fillet, a cylinder, a bore, bending by a bounded
// angle), measured in the plane of its mean normal.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace feasiflow::geometry {

struct Surface {
  bool curved = false;          // a curved patch: normal and plane are the patch's mean ones
  Eigen::Vector3d normal;       // unit outward normal (area-weighted mean of the facets')
  double offset_mm = 0.0;       // plane: normal · x = offset_mm, through the centroid when curved
  double area_mm2 = 0.0;
  Eigen::Vector3d centroid_mm;  // area-weighted centroid of the triangles
  // In-plane frame of the minimum-area bounding rectangle of the surface: axis_u along its longer
  // side, axis_v = normal × axis_u; extents_mm = (length along u, length along v), u ≥ v.
  Eigen::Vector3d axis_u;
  Eigen::Vector3d axis_v;
  Eigen::Vector2d extents_mm;
  Eigen::Vector3d rectangle_center_mm;  // centre of that bounding rectangle, on the plane
  Eigen::MatrixX3d triangles_mm;        // 3·#T × 3: rows 3t, 3t+1, 3t+2 are the corners of triangle t
};

// Returns surface mapped by pose (a rigid transform, mm).
Surface transformed(const Surface& surface, const Eigen::Isometry3d& pose);

// Points on the surface: every distinct triangle corner plus a grid of spacing_mm in the surface's
// (axis_u, axis_v) frame, clipped to the triangles; on a curved patch, whose facets are small, the
// corners and the facet centroids instead, every k-th of them so that about four points stand on
// each spacing² of area. Output: #P×3 (mm).
Eigen::MatrixX3d sample_surface(const Surface& surface, double spacing_mm);

// Recomputes area, centroid, plane and bounding rectangle of a planar surface from its triangles,
// with the given outward unit normal (for a curved patch: its mean normal, then set curved). Used
// by segmentation and by tests that build surfaces by hand.
Surface surface_from_triangles(const Eigen::MatrixX3d& triangles_mm, const Eigen::Vector3d& normal);

}  // namespace feasiflow::geometry
