#include "geometry/surface_distances.h"

#include <flann/algorithms/dist.h>
#include <flann/algorithms/kdtree_single_index.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace feasiflow::geometry {

namespace {

using SampleTree = flann::KDTreeSingleIndex<flann::L2_Simple<float>>;

// FLANN's view of a cloud: its points' x, y, z, strided as PCL stores them.
flann::Matrix<float> as_matrix(const pcl::PointCloud<pcl::PointXYZ>& cloud) {
  return {const_cast<float*>(&cloud.points[0].x), cloud.size(), 3, sizeof(pcl::PointXYZ)};
}

struct SampledSurface {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  // PCL's k-d tree, FLANN's exact single tree, used directly: PCL's KdTreeFLANN opens an OpenMP
  // region per query point, and threads scoring designs side by side then spent most of their
  // time in futex wake-ups; a whole cloud per query call here, compiled without OpenMP.
  std::unique_ptr<SampleTree> tree;  // built when the surface is first queried against
  Eigen::Vector3d lo, hi;  // bounding box of the samples
};

// Nearest-neighbour distances from the points of `from` to the tree of `to`: (min, mean).
std::pair<double, double> directed_distance(const SampledSurface& from, SampledSurface& to) {
  if (!to.tree) {
    to.tree = std::make_unique<SampleTree>(as_matrix(to.cloud), flann::KDTreeSingleIndexParams(15));
    to.tree->buildIndex();
  }
  const std::size_t n = from.cloud.size();
  std::vector<std::size_t> index(n);
  std::vector<float> squared(n);
  flann::Matrix<std::size_t> index_matrix(index.data(), n, 1);
  flann::Matrix<float> squared_matrix(squared.data(), n, 1);
  to.tree->knnSearch(as_matrix(from.cloud), index_matrix, squared_matrix, 1, flann::SearchParams(flann::FLANN_CHECKS_UNLIMITED, 0.0f, false));
  double min_d = std::numeric_limits<double>::infinity(), sum = 0.0;
  for (const float d2 : squared) {
    const double d = std::sqrt(static_cast<double>(d2));
    min_d = std::min(min_d, d);
    sum += d;
  }
  return {min_d, sum / static_cast<double>(n)};
}

// The tie-break between two surfaces with as many samples: the smaller area, then the
// lexicographically smaller centroid.
bool queries_first(const Surface& a, const Surface& b) {
  const double scale = std::max({1.0, a.area_mm2, b.area_mm2});
  if (std::abs(a.area_mm2 - b.area_mm2) > 1e-9 * scale) return a.area_mm2 < b.area_mm2;
  return std::lexicographical_compare(a.centroid_mm.data(), a.centroid_mm.data() + 3, b.centroid_mm.data(), b.centroid_mm.data() + 3);
}

}  // namespace

std::vector<SurfaceDistance> surface_distances(const std::vector<Surface>& surfaces,
                                               const std::vector<int>& part_of_surface,
                                               const DistanceOptions& options, int only_part) {
  std::vector<SampledSurface> sampled(surfaces.size());
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    const double spacing = std::max(options.sample_spacing_mm, std::sqrt(surfaces[i].area_mm2 / options.max_samples_per_surface));
    const Eigen::MatrixX3d points = sample_surface(surfaces[i], spacing);
    sampled[i].cloud.reserve(points.rows());
    for (Eigen::Index r = 0; r < points.rows(); ++r) {
      sampled[i].cloud.push_back(pcl::PointXYZ(static_cast<float>(points(r, 0)), static_cast<float>(points(r, 1)),
                                               static_cast<float>(points(r, 2))));
    }
    sampled[i].lo = points.colwise().minCoeff().transpose();
    sampled[i].hi = points.colwise().maxCoeff().transpose();
  }

  std::vector<SurfaceDistance> out;
  for (std::size_t a = 0; a < surfaces.size(); ++a) {
    for (std::size_t b = a + 1; b < surfaces.size(); ++b) {
      if (part_of_surface[a] == part_of_surface[b]) continue;
      if (only_part >= 0 && part_of_surface[a] != only_part && part_of_surface[b] != only_part) continue;
      // The distance between bounding boxes is a lower bound: skip pairs surely out of range.
      const Eigen::Vector3d box_gap =
          (sampled[b].lo - sampled[a].hi).cwiseMax(sampled[a].lo - sampled[b].hi).cwiseMax(0.0);
      if (box_gap.norm() > options.radius_mm) continue;
      // One direction suffices for the minimum; the mean is the smaller sample set's (the cheaper
      // query). A tie is broken by the surfaces' geometry, never by their index, so that the
      // distances do not depend on the order of the parts.
      const bool a_queries = sampled[a].cloud.size() != sampled[b].cloud.size()
                                 ? sampled[a].cloud.size() < sampled[b].cloud.size()
                                 : queries_first(surfaces[a], surfaces[b]);
      const auto [min_d, mean_d] = a_queries ? directed_distance(sampled[a], sampled[b])
                                             : directed_distance(sampled[b], sampled[a]);
      if (min_d > options.radius_mm) continue;
      out.push_back({static_cast<int>(a), static_cast<int>(b), min_d, mean_d});
    }
  }
  return out;
}

}  // namespace feasiflow::geometry
