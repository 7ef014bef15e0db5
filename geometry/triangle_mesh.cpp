#include "geometry/triangle_mesh.h"

namespace feasiflow::geometry {

namespace {

// Calls visit(a, b, c) with the corners of every triangle.
template <typename Visit>
void for_each_triangle(const TriangleMesh& mesh, Visit visit) {
  for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f) {
    visit(Eigen::Vector3d(mesh.vertices_mm.row(mesh.faces(f, 0))),
          Eigen::Vector3d(mesh.vertices_mm.row(mesh.faces(f, 1))),
          Eigen::Vector3d(mesh.vertices_mm.row(mesh.faces(f, 2))));
  }
}

}  // namespace

TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Isometry3d& pose) {
  TriangleMesh out;
  out.faces = mesh.faces;
  out.vertices_mm = (mesh.vertices_mm * pose.linear().transpose()).rowwise() +
                    pose.translation().transpose();
  return out;
}

double enclosed_volume(const TriangleMesh& mesh) {
  double six_volume = 0.0;
  for_each_triangle(mesh, [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    six_volume += a.dot(b.cross(c));
  });
  return six_volume / 6.0;
}

double surface_area(const TriangleMesh& mesh) {
  double twice_area = 0.0;
  for_each_triangle(mesh, [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    twice_area += (b - a).cross(c - a).norm();
  });
  return twice_area / 2.0;
}

}  // namespace feasiflow::geometry
