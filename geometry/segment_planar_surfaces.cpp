#include "geometry/segment_planar_surfaces.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Shape_detection/Region_growing/Region_growing.h>
#include <CGAL/Shape_detection/Region_growing/Region_growing_on_polygon_mesh.h>

#include <algorithm>
#include <cmath>

#include "geometry/internal/cgal_surface_mesh.h"

namespace feasiflow::geometry {

namespace {

using FaceRange = SurfaceMesh::Face_range;
using NeighborQuery = CGAL::Shape_detection::Polygon_mesh::One_ring_neighbor_query<SurfaceMesh>;
using PlaneRegion =
    CGAL::Shape_detection::Polygon_mesh::Least_squares_plane_fit_region<CgalKernel, SurfaceMesh>;
using PlaneSorting =
    CGAL::Shape_detection::Polygon_mesh::Least_squares_plane_fit_sorting<CgalKernel, SurfaceMesh,
                                                                         NeighborQuery>;
using RegionGrowing =
    CGAL::Shape_detection::Region_growing<FaceRange, NeighborQuery, PlaneRegion,
                                          PlaneSorting::Seed_map>;
// Visibility is an estimate over many rays: plain double arithmetic is enough and much faster than
// exact predicates on rays that graze faces.
using RayKernel = CGAL::Simple_cartesian<double>;
using RayTriangles = std::vector<RayKernel::Triangle_3>;
using AabbPrimitive = CGAL::AABB_triangle_primitive<RayKernel, RayTriangles::const_iterator>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<RayKernel, AabbPrimitive>>;

struct Region {
  Eigen::Vector3d normal;
  double offset_mm;
  std::vector<std::size_t> faces;
};

Eigen::Vector3d corner(const TriangleMesh& mesh, std::size_t f, int k) {
  return mesh.vertices_mm.row(mesh.faces(static_cast<Eigen::Index>(f), k)).transpose();
}

Eigen::MatrixX3d region_triangles(const TriangleMesh& mesh, const std::vector<std::size_t>& faces) {
  Eigen::MatrixX3d out(3 * faces.size(), 3);
  for (std::size_t i = 0; i < faces.size(); ++i) {
    for (int k = 0; k < 3; ++k) out.row(3 * i + k) = corner(mesh, faces[i], k).transpose();
  }
  return out;
}

// Area-weighted mean of the face normals of a region (outward, since the mesh is oriented).
Eigen::Vector3d region_normal(const TriangleMesh& mesh, const std::vector<std::size_t>& faces) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t f : faces) {
    sum += (corner(mesh, f, 1) - corner(mesh, f, 0)).cross(corner(mesh, f, 2) - corner(mesh, f, 0));
  }
  return sum.normalized();
}

bool is_exterior(const PlanarSurface& region, const AabbTree& tree,
                 const SurfaceSegmentationOptions& options) {
  // At least 8 samples across the short side, at most about max_visibility_samples in all.
  const double spacing = std::max({std::min(options.visibility_spacing_mm, region.extents_mm.y() / 8.0),
                                   std::sqrt(region.area_mm2 / options.max_visibility_samples), 1e-3});
  const Eigen::MatrixX3d samples = sample_surface(region, spacing);
  const double lift_mm = 1e-4 * std::max(1.0, region.extents_mm.x());
  const auto needed = static_cast<Eigen::Index>(std::ceil(options.min_visible_fraction * samples.rows()));
  Eigen::Index visible = 0;
  for (Eigen::Index i = 0; i < samples.rows(); ++i) {
    if (visible >= needed) return true;
    if (visible + (samples.rows() - i) < needed) return false;
    const Eigen::Vector3d start = samples.row(i).transpose() + lift_mm * region.normal;
    const RayKernel::Ray_3 ray(RayKernel::Point_3(start.x(), start.y(), start.z()),
                               RayKernel::Vector_3(region.normal.x(), region.normal.y(), region.normal.z()));
    if (!tree.do_intersect(ray)) ++visible;
  }
  return visible >= needed;
}

// Regions on one plane with one normal merged into one surface each, ordered by decreasing area
// (then centroid) and at most max_surfaces kept.
std::vector<PlanarSurface> merged_surfaces(const TriangleMesh& mesh, const std::vector<Region>& regions, const SurfaceSegmentationOptions& options) {
  const double cos_tolerance = std::cos(options.max_normal_angle_deg * M_PI / 180.0);
  std::vector<Region> merged;
  for (const auto& [normal, offset_mm, faces_of_region] : regions) {
    auto same_plane = [&](const Region& r) {
      return r.normal.dot(normal) >= cos_tolerance && std::abs(r.offset_mm - offset_mm) <= options.coplanar_offset_mm;
    };
    auto it = std::find_if(merged.begin(), merged.end(), same_plane);
    if (it == merged.end()) {
      merged.push_back({normal, offset_mm, faces_of_region});
    } else {
      it->faces.insert(it->faces.end(), faces_of_region.begin(), faces_of_region.end());
    }
  }
  std::vector<PlanarSurface> surfaces;
  for (Region& region : merged) {
    std::sort(region.faces.begin(), region.faces.end());
    surfaces.push_back(planar_surface_from_triangles(region_triangles(mesh, region.faces), region_normal(mesh, region.faces)));
  }
  // Areas equal to 1e-6 of the largest count as equal (faces of one size differ by rounding), then
  // the centroid decides. Quantised, so that the order is a strict weak one whatever the areas.
  double largest = 1.0;
  for (const PlanarSurface& s : surfaces) largest = std::max(largest, s.area_mm2);
  const auto area_key = [&](const PlanarSurface& s) { return std::llround(s.area_mm2 / (1e-6 * largest)); };
  std::sort(surfaces.begin(), surfaces.end(), [&](const PlanarSurface& a, const PlanarSurface& b) {
    if (area_key(a) != area_key(b)) return area_key(a) > area_key(b);
    return std::lexicographical_compare(a.centroid_mm.data(), a.centroid_mm.data() + 3,
                                        b.centroid_mm.data(), b.centroid_mm.data() + 3);
  });
  if (static_cast<int>(surfaces.size()) > options.max_surfaces) surfaces.resize(static_cast<std::size_t>(std::max(0, options.max_surfaces)));
  return surfaces;
}

}  // namespace

PlanarRegions segment_planar_regions(const TriangleMesh& mesh, const SurfaceSegmentationOptions& options) {
  if (mesh.faces.rows() == 0) return {};
  const SurfaceMesh cgal_mesh = to_surface_mesh(mesh);
  NeighborQuery neighbors(cgal_mesh);
  // The point maps must be passed: default-constructed Surface_mesh property maps are empty.
  PlaneRegion plane_fit(cgal_mesh, options.max_plane_distance_mm, options.max_normal_angle_deg, 1,
                        cgal_mesh.points());
  PlaneSorting sorting(cgal_mesh, neighbors, cgal_mesh.points());
  sorting.sort();
  RegionGrowing growing(faces(cgal_mesh), neighbors, plane_fit, sorting.seed_map());
  std::vector<std::vector<std::size_t>> grown;
  growing.detect(std::back_inserter(grown));

  RayTriangles triangles;
  triangles.reserve(static_cast<std::size_t>(mesh.faces.rows()));
  for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f) {
    auto point = [&](int k) {
      const Eigen::Vector3d p = corner(mesh, static_cast<std::size_t>(f), k);
      return RayKernel::Point_3(p.x(), p.y(), p.z());
    };
    triangles.emplace_back(point(0), point(1), point(2));
  }
  const AabbTree tree(triangles.begin(), triangles.end());

  // Regions that are not tessellation crumbs (tested before the costly visibility rays), exterior
  // or interior by what their sample points see.
  const double min_area_mm2 = options.min_area_fraction * surface_area(mesh);
  std::vector<Region> exterior, interior;
  for (const std::vector<std::size_t>& faces_of_region : grown) {
    const Eigen::Vector3d normal = region_normal(mesh, faces_of_region);
    if (!normal.allFinite()) continue;
    const PlanarSurface candidate = planar_surface_from_triangles(region_triangles(mesh, faces_of_region), normal);
    const bool crumb = candidate.area_mm2 < min_area_mm2 || candidate.extents_mm.y() < options.min_width_mm;
    if (candidate.area_mm2 <= 0.0 || crumb) continue;
    (is_exterior(candidate, tree, options) ? exterior : interior).push_back({normal, candidate.offset_mm, faces_of_region});
  }
  return {merged_surfaces(mesh, exterior, options), merged_surfaces(mesh, interior, options)};
}

std::vector<PlanarSurface> segment_planar_surfaces(const TriangleMesh& mesh, const SurfaceSegmentationOptions& options) {
  return segment_planar_regions(mesh, options).exterior;
}

}  // namespace feasiflow::geometry
