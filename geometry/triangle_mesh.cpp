#include "geometry/triangle_mesh.h"

#include <cmath>
#include <map>
#include <utility>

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

TriangleMesh box_mesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh mesh;
  mesh.vertices_mm.resize(8, 3);
  for (int i = 0; i < 8; ++i) {
    mesh.vertices_mm.row(i) << (i & 1 ? hi.x() : lo.x()), (i & 2 ? hi.y() : lo.y()), (i & 4 ? hi.z() : lo.z());
  }
  mesh.faces.resize(12, 3);
  mesh.faces << 0, 2, 1, 1, 2, 3,  // z = lo
      4, 5, 6, 5, 7, 6,            // z = hi
      0, 1, 4, 1, 5, 4,            // y = lo
      2, 6, 3, 3, 6, 7,            // y = hi
      0, 4, 2, 2, 4, 6,            // x = lo
      1, 3, 5, 3, 7, 5;            // x = hi
  return mesh;
}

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

Eigen::Vector3d volume_centroid(const TriangleMesh& mesh) {
  // Each triangle with the origin spans a tetrahedron of signed volume a·(b×c)/6 and centroid
  // (a+b+c)/4; about a vertex of the mesh, so that far-off designs lose no precision.
  if (mesh.vertices_mm.rows() == 0) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d origin = mesh.vertices_mm.row(0).transpose();
  double six_volume = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for_each_triangle(mesh, [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    const double v = (a - origin).dot((b - origin).cross(c - origin));
    six_volume += v;
    moment += v * (a + b + c - 3.0 * origin) / 4.0;
  });
  if (std::abs(six_volume) < 1e-12) return mesh.vertices_mm.colwise().mean().transpose();
  return origin + moment / six_volume;
}

double surface_area(const TriangleMesh& mesh) {
  double twice_area = 0.0;
  for_each_triangle(mesh, [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    twice_area += (b - a).cross(c - a).norm();
  });
  return twice_area / 2.0;
}

int boundary_edge_count(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> faces_of_edge;
  for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int a = mesh.faces(f, c), b = mesh.faces(f, (c + 1) % 3);
      ++faces_of_edge[{std::min(a, b), std::max(a, b)}];
    }
  }
  int boundary = 0;
  for (const auto& [edge, faces] : faces_of_edge) boundary += faces == 1 ? 1 : 0;
  return boundary;
}

}  // namespace feasiflow::geometry
