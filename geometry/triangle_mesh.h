// TriangleMesh: an indexed triangle mesh, libigl style.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace feasiflow::geometry {

struct TriangleMesh {
  Eigen::MatrixX3d vertices_mm;  // #V×3 vertex positions (mm)
  Eigen::MatrixX3i faces;        // #F×3 vertex indices, counter-clockwise seen from outside
};

// The closed, outward-oriented box [lo, hi] (mm): 8 vertices, 12 triangles.
TriangleMesh box_mesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

// Returns mesh with every vertex mapped by pose (a rigid transform, mm).
TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Isometry3d& pose);

// Signed volume (mm³) enclosed by a closed, outward-oriented mesh; positive when oriented outward.
double enclosed_volume(const TriangleMesh& mesh);

// Centroid (mm) of the solid a closed, outward-oriented mesh encloses: its centre of mass at
// uniform density. The mean vertex when the mesh encloses no volume.
Eigen::Vector3d volume_centroid(const TriangleMesh& mesh);

// Total surface area (mm²).
double surface_area(const TriangleMesh& mesh);

// Edges with one face only: 0 for a closed mesh (load_mesh splits non-manifold vertices, so a
// non-manifold mesh shows up here too).
int boundary_edge_count(const TriangleMesh& mesh);

}  // namespace feasiflow::geometry
