#include "geometry/segment_surfaces.h"

#include <algorithm>
#include <cmath>

#include "geometry/internal/face_adjacency.h"
#include "geometry/internal/planar_regions.h"
#include "geometry/internal/triangle_tree.h"

namespace feasiflow::geometry {

namespace {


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

// Twice the face's area times its unit normal.
Eigen::Vector3d face_normal(const TriangleMesh& mesh, std::size_t f) {
  return (corner(mesh, f, 1) - corner(mesh, f, 0)).cross(corner(mesh, f, 2) - corner(mesh, f, 0));
}

// Area-weighted mean of the face normals of a region (outward, since the mesh is oriented).
Eigen::Vector3d region_normal(const TriangleMesh& mesh, const std::vector<std::size_t>& faces) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t f : faces) {
    sum += face_normal(mesh, f);
  }
  return sum.normalized();
}

// Whether at least min_visible_fraction of the rays (start point, unit direction) leave the part.
bool mostly_visible(const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& rays, double lift_mm,
                    const internal::TriangleTree& tree, const SurfaceSegmentationOptions& options) {
  const auto count = static_cast<std::ptrdiff_t>(rays.size());
  const auto needed = static_cast<std::ptrdiff_t>(std::ceil(options.min_visible_fraction * static_cast<double>(count)));
  std::ptrdiff_t visible = 0;
  for (std::ptrdiff_t i = 0; i < count; ++i) {
    if (visible >= needed) return true;
    if (visible + (count - i) < needed) return false;
    const auto& [point, direction] = rays[static_cast<std::size_t>(i)];
    const Eigen::Vector3d start = point + lift_mm * direction;
    const internal::TreeKernel::Ray_3 ray(internal::TreeKernel::Point_3(start.x(), start.y(), start.z()),
                                          internal::TreeKernel::Vector_3(direction.x(), direction.y(), direction.z()));
    if (!tree.do_intersect(ray)) ++visible;
  }
  return visible >= needed;
}

bool is_exterior(const Surface& region, const internal::TriangleTree& tree, const SurfaceSegmentationOptions& options) {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> rays;
  if (region.curved) {
    // From facet centroids along each facet's own normal, every k-th facet to bound the ray count.
    const Eigen::Index facets = region.triangles_mm.rows() / 3;
    const auto stride = std::max<Eigen::Index>(1, static_cast<Eigen::Index>(std::ceil(static_cast<double>(facets) / options.max_visibility_samples)));
    for (Eigen::Index t = 0; t < facets; t += stride) {
      const Eigen::Vector3d a = region.triangles_mm.row(3 * t), b = region.triangles_mm.row(3 * t + 1), c = region.triangles_mm.row(3 * t + 2);
      const Eigen::Vector3d n = (b - a).cross(c - a);
      if (n.norm() > 0.0) rays.emplace_back((a + b + c) / 3.0, n.normalized());
    }
  } else {
    // At least 8 samples across the short side, at most about max_visibility_samples in all.
    const double spacing = std::max({std::min(options.visibility_spacing_mm, region.extents_mm.y() / 8.0),
                                     std::sqrt(region.area_mm2 / options.max_visibility_samples), 1e-3});
    const Eigen::MatrixX3d samples = sample_surface(region, spacing);
    for (Eigen::Index i = 0; i < samples.rows(); ++i) rays.emplace_back(samples.row(i).transpose(), region.normal);
  }
  return mostly_visible(rays, 1e-4 * std::max(1.0, region.extents_mm.x()), tree, options);
}

// Regions on one plane with one normal merged into one surface each.
std::vector<Surface> merged_surfaces(const TriangleMesh& mesh, const std::vector<Region>& regions, const SurfaceSegmentationOptions& options) {
  const double cos_tolerance = std::cos(options.max_normal_angle_deg * M_PI / 180.0);
  std::vector<Region> merged;
  for (const auto& [normal, offset_mm, faces_of_region] : regions) {
    auto same_plane = [&, &normal = normal, &offset_mm = offset_mm](const Region& r) {
      return r.normal.dot(normal) >= cos_tolerance && std::abs(r.offset_mm - offset_mm) <= options.coplanar_offset_mm;
    };
    auto it = std::find_if(merged.begin(), merged.end(), same_plane);
    if (it == merged.end()) {
      merged.push_back({normal, offset_mm, faces_of_region});
    } else {
      it->faces.insert(it->faces.end(), faces_of_region.begin(), faces_of_region.end());
    }
  }
  std::vector<Surface> surfaces;
  for (Region& region : merged) {
    std::sort(region.faces.begin(), region.faces.end());
    surfaces.push_back(surface_from_triangles(region_triangles(mesh, region.faces), region_normal(mesh, region.faces)));
  }
  return surfaces;
}

// Ordered by decreasing area (then centroid), at most max_surfaces kept.
std::vector<Surface> ordered_and_bounded(std::vector<Surface> surfaces, const SurfaceSegmentationOptions& options) {
  // Areas equal to 1e-6 of the largest count as equal (faces of one size differ by rounding), then
  // the centroid decides. Quantised, so that the order is a strict weak one whatever the areas.
  double largest = 1.0;
  for (const Surface& s : surfaces) largest = std::max(largest, s.area_mm2);
  const auto area_key = [&](const Surface& s) { return std::llround(s.area_mm2 / (1e-6 * largest)); };
  std::sort(surfaces.begin(), surfaces.end(), [&](const Surface& a, const Surface& b) {
    if (area_key(a) != area_key(b)) return area_key(a) > area_key(b);
    // Centroids to 1e-6 mm: two faces centred on one line differ along it by rounding only.
    for (int k = 0; k < 3; ++k) {
      const long long ka = std::llround(a.centroid_mm[k] * 1e6), kb = std::llround(b.centroid_mm[k] * 1e6);
      if (ka != kb) return ka < kb;
    }
    return false;
  });
  if (static_cast<int>(surfaces.size()) > options.max_surfaces) surfaces.resize(static_cast<std::size_t>(std::max(0, options.max_surfaces)));
  return surfaces;
}

// Grows the free faces (those in no planar surface) into curved patches: breadth-first over shared
// edges from the largest free face not yet taken (ties: the lower centroid), so that the patches do
// not depend on face order.
std::vector<std::vector<std::size_t>> curved_patches(const TriangleMesh& mesh, const FaceAdjacency& adjacency,
                                                     const std::vector<bool>& free_face,
                                                     const SurfaceSegmentationOptions& options) {
  const std::size_t n = free_face.size();
  std::vector<Eigen::Vector3d> unit_normal(n), centroid(n);
  std::vector<double> area(n, 0.0);
  std::vector<std::size_t> seeds;
  for (std::size_t f = 0; f < n; ++f) {
    if (!free_face[f]) continue;
    const Eigen::Vector3d normal = face_normal(mesh, f);
    area[f] = 0.5 * normal.norm();
    if (area[f] <= 0.0) continue;
    unit_normal[f] = normal.normalized();
    centroid[f] = (corner(mesh, f, 0) + corner(mesh, f, 1) + corner(mesh, f, 2)) / 3.0;
    seeds.push_back(f);
  }
  std::sort(seeds.begin(), seeds.end(), [&](std::size_t a, std::size_t b) {
    if (area[a] != area[b]) return area[a] > area[b];
    return std::lexicographical_compare(centroid[a].data(), centroid[a].data() + 3, centroid[b].data(), centroid[b].data() + 3);
  });
  const double cos_bend = std::cos(options.max_patch_bend_deg * M_PI / 180.0);
  const double cos_spread = std::cos(options.max_patch_spread_deg * M_PI / 180.0);
  std::vector<bool> taken(n, false);
  std::vector<std::vector<std::size_t>> patches;
  for (const std::size_t seed : seeds) {
    if (taken[seed]) continue;
    taken[seed] = true;
    std::vector<std::size_t> patch{seed};
    for (std::size_t next = 0; next < patch.size(); ++next) {
      const std::size_t f = patch[next];
      for (std::size_t i = adjacency.offsets[f]; i < adjacency.offsets[f + 1]; ++i) {
        const std::size_t g = adjacency.neighbours[i];
        if (taken[g] || area[g] <= 0.0) continue;
        if (unit_normal[g].dot(unit_normal[f]) < cos_bend || unit_normal[g].dot(unit_normal[seed]) < cos_spread) continue;
        taken[g] = true;
        patch.push_back(g);
      }
    }
    std::sort(patch.begin(), patch.end());
    patches.push_back(std::move(patch));
  }
  return patches;
}

}  // namespace

SegmentedSurfaces segment_surfaces(const TriangleMesh& mesh, const SurfaceSegmentationOptions& options) {
  if (mesh.faces.rows() == 0) return {};
  const FaceAdjacency adjacency = face_adjacency(mesh);
  const std::vector<std::vector<std::size_t>> grown =
      grow_planar_regions(mesh, adjacency, options.max_plane_distance_mm, options.max_normal_angle_deg);

  internal::TreeTriangles triangles;
  triangles.reserve(static_cast<std::size_t>(mesh.faces.rows()));
  for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f) {
    auto point = [&](int k) {
      const Eigen::Vector3d p = corner(mesh, static_cast<std::size_t>(f), k);
      return internal::TreeKernel::Point_3(p.x(), p.y(), p.z());
    };
    triangles.emplace_back(point(0), point(1), point(2));
  }
  const internal::TriangleTree tree(triangles.begin(), triangles.end());

  // Planar regions that are not tessellation crumbs (tested before the costly visibility rays),
  // exterior or interior by what their sample points see; the crumbs' faces are free for patches.
  const double min_area_mm2 = options.min_area_fraction * surface_area(mesh);
  std::vector<Region> exterior, interior;
  std::vector<bool> free_face(static_cast<std::size_t>(mesh.faces.rows()), false);
  for (const std::vector<std::size_t>& faces_of_region : grown) {
    const Eigen::Vector3d normal = region_normal(mesh, faces_of_region);
    if (normal.allFinite()) {
      const Surface candidate = surface_from_triangles(region_triangles(mesh, faces_of_region), normal);
      if (candidate.area_mm2 >= min_area_mm2 && candidate.extents_mm.y() >= options.min_width_mm) {
        (is_exterior(candidate, tree, options) ? exterior : interior).push_back({normal, candidate.offset_mm, faces_of_region});
        continue;
      }
    }
    for (const std::size_t f : faces_of_region) free_face[f] = true;
  }
  SegmentedSurfaces out{merged_surfaces(mesh, exterior, options), merged_surfaces(mesh, interior, options)};
  for (const std::vector<std::size_t>& patch : curved_patches(mesh, adjacency, free_face, options)) {
    const Eigen::Vector3d normal = region_normal(mesh, patch);
    if (!normal.allFinite()) continue;
    Surface surface = surface_from_triangles(region_triangles(mesh, patch), normal);
    if (!(surface.area_mm2 > 0.0)) continue;
    surface.curved = true;
    // A bore's sectors are small beside a plate's faces, but a dowel in the bore touches them, and
    // interior patches stay out of the graph unless touched: the area rule is for exterior ones.
    if (is_exterior(surface, tree, options)) {
      if (surface.area_mm2 >= min_area_mm2) out.exterior.push_back(std::move(surface));
    } else {
      out.interior.push_back(std::move(surface));
    }
  }
  out.exterior = ordered_and_bounded(std::move(out.exterior), options);
  out.interior = ordered_and_bounded(std::move(out.interior), options);
  return out;
}

}  // namespace feasiflow::geometry
