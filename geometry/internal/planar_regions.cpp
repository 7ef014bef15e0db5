#include "geometry/internal/planar_regions.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace feasiflow::geometry {

namespace {

Eigen::Vector3d corner(const TriangleMesh& mesh, std::size_t f, int k) {
  return mesh.vertices_mm.row(mesh.faces(static_cast<Eigen::Index>(f), k)).transpose();
}

// The plane fitted to a region's vertices, from sums relative to an origin near the region (so the
// squares keep their precision far from the mesh's origin).
class PlaneFit {
 public:
  PlaneFit(const Eigen::Vector3d& origin, const Eigen::Vector3d& normal) : origin_(origin), normal_(normal), point_(origin) {}

  // Adds a face's three vertices and its area-weighted normal (which decides the plane's side).
  void add(const TriangleMesh& mesh, std::size_t f, const Eigen::Vector3d& area_normal) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = corner(mesh, f, k) - origin_;
      sum_ += p;
      sum_outer_ += p * p.transpose();
    }
    count_ += 3;
    normal_sum_ += area_normal;
  }

  void refit() {
    const Eigen::Vector3d mean = sum_ / count_;
    const Eigen::Matrix3d covariance = sum_outer_ / count_ - mean * mean.transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
    const Eigen::Vector3d normal = solver.eigenvectors().col(0);
    if (!normal.allFinite()) return;
    normal_ = normal.dot(normal_sum_) < 0.0 ? Eigen::Vector3d(-normal) : normal;
    point_ = origin_ + mean;
  }

  double distance_mm(const Eigen::Vector3d& p) const { return std::abs((p - point_).dot(normal_)); }
  const Eigen::Vector3d& normal() const { return normal_; }

 private:
  Eigen::Vector3d origin_, normal_, point_;
  Eigen::Vector3d sum_ = Eigen::Vector3d::Zero(), normal_sum_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_outer_ = Eigen::Matrix3d::Zero();
  double count_ = 0.0;
};

}  // namespace

std::vector<std::vector<std::size_t>> grow_planar_regions(const TriangleMesh& mesh, const FaceAdjacency& adjacency,
                                                          double max_plane_distance_mm, double max_normal_angle_deg) {
  const auto n = static_cast<std::size_t>(mesh.faces.rows());
  std::vector<Eigen::Vector3d> area_normal(n), unit_normal(n), centroid(n);
  std::vector<double> area(n);
  for (std::size_t f = 0; f < n; ++f) {
    area_normal[f] = 0.5 * (corner(mesh, f, 1) - corner(mesh, f, 0)).cross(corner(mesh, f, 2) - corner(mesh, f, 0));
    area[f] = area_normal[f].norm();
    unit_normal[f] = area[f] > 0.0 ? Eigen::Vector3d(area_normal[f] / area[f]) : Eigen::Vector3d::Zero();
    centroid[f] = (corner(mesh, f, 0) + corner(mesh, f, 1) + corner(mesh, f, 2)) / 3.0;
  }
  // Flatness: the cosine of the largest turn to a neighbour, quantised so that rounding noise
  // does not outrank the area.
  std::vector<long long> flatness(n, 0);
  std::vector<std::size_t> seeds;
  for (std::size_t f = 0; f < n; ++f) {
    if (!(area[f] > 0.0)) continue;
    double least = 1.0;
    for (std::size_t i = adjacency.offsets[f]; i < adjacency.offsets[f + 1]; ++i) {
      const std::size_t g = adjacency.neighbours[i];
      if (area[g] > 0.0) least = std::min(least, unit_normal[f].dot(unit_normal[g]));
    }
    flatness[f] = std::llround(least * 1e6);
    seeds.push_back(f);
  }
  std::sort(seeds.begin(), seeds.end(), [&](std::size_t a, std::size_t b) {
    if (flatness[a] != flatness[b]) return flatness[a] > flatness[b];
    if (area[a] != area[b]) return area[a] > area[b];
    return std::lexicographical_compare(centroid[a].data(), centroid[a].data() + 3, centroid[b].data(), centroid[b].data() + 3);
  });

  const double cos_tolerance = std::cos(max_normal_angle_deg * M_PI / 180.0);
  std::vector<bool> taken(n, false);
  std::vector<std::vector<std::size_t>> regions;
  for (const std::size_t seed : seeds) {
    if (taken[seed]) continue;
    taken[seed] = true;
    PlaneFit plane(centroid[seed], unit_normal[seed]);
    plane.add(mesh, seed, area_normal[seed]);
    std::vector<std::size_t> region{seed};
    const auto fits = [&](std::size_t g) {
      if (unit_normal[g].dot(plane.normal()) < cos_tolerance) return false;
      for (int k = 0; k < 3; ++k) {
        if (plane.distance_mm(corner(mesh, g, k)) > max_plane_distance_mm) return false;
      }
      return true;
    };
    // One ring is region[ring_begin, ring_end); its accepted neighbours form the next ring.
    for (std::size_t ring_begin = 0, ring_end = 1; ring_begin < ring_end; ring_begin = ring_end, ring_end = region.size()) {
      for (std::size_t next = ring_begin; next < ring_end; ++next) {
        const std::size_t f = region[next];
        for (std::size_t i = adjacency.offsets[f]; i < adjacency.offsets[f + 1]; ++i) {
          const std::size_t g = adjacency.neighbours[i];
          if (taken[g] || !(area[g] > 0.0) || !fits(g)) continue;
          taken[g] = true;
          region.push_back(g);
          plane.add(mesh, g, area_normal[g]);
        }
      }
      if (region.size() > ring_end) plane.refit();
    }
    std::sort(region.begin(), region.end());
    regions.push_back(std::move(region));
  }
  return regions;
}

}  // namespace feasiflow::geometry
