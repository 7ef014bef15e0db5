// PlanarSurface: one planar face of a part (possibly several disconnected regions on one plane, such
// as the two strips of a slotted profile face), with the measures the graph and the planner use.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace feasiflow::geometry {

struct PlanarSurface {
  Eigen::Vector3d normal;       // unit outward normal
  double offset_mm = 0.0;       // plane: normal · x = offset_mm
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
PlanarSurface transformed(const PlanarSurface& surface, const Eigen::Isometry3d& pose);

// Points on the surface: every distinct triangle corner plus a grid of spacing_mm in the surface's
// (axis_u, axis_v) frame, clipped to the triangles. Output: #P×3 (mm).
Eigen::MatrixX3d sample_surface(const PlanarSurface& surface, double spacing_mm);

// Recomputes area, centroid, plane and bounding rectangle of a surface from its triangles, with
// the given outward unit normal. Used by segmentation and by tests that build surfaces by hand.
PlanarSurface planar_surface_from_triangles(const Eigen::MatrixX3d& triangles_mm,
                                            const Eigen::Vector3d& normal);

}  // namespace feasiflow::geometry
