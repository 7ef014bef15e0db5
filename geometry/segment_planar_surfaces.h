// segment_planar_surfaces: split a part's mesh into its planar exterior surfaces.
#pragma once

#include <vector>

#include "geometry/planar_surface.h"
#include "geometry/triangle_mesh.h"

namespace feasiflow::geometry {

struct SurfaceSegmentationOptions {
  double max_plane_distance_mm = 0.05;  // region growing: farthest face vertex from the region plane
  double max_normal_angle_deg = 2.0;    // region growing and merging: normal deviation
  double coplanar_offset_mm = 0.05;     // merging: plane offsets closer than this are one plane
  // A region is exterior when at least this fraction of its sample points see open space along the
  // outward normal (a ray that leaves the part). Slot walls, slot floors behind lips and bore facets
  // are interior and are dropped: no other part can rest on them.
  double min_visible_fraction = 0.75;
  double visibility_spacing_mm = 1.0;   // sample spacing for that test (finer on narrow regions)…
  double max_visibility_samples = 400;  // …but coarser on large ones, to bound the ray count
  // CAD tessellations turn the facets of a fillet, chamfer or small hole into regions of their own.
  // Regions smaller than this fraction of the part's area, or narrower than min_width_mm (the
  // strips a fillet's facets make), are no surfaces: nothing rests on them. A part keeps at most
  // max_surfaces, the largest, so surfaces and graph edges stay bounded however fine the mesh.
  double min_area_fraction = 1e-3;
  double min_width_mm = 1.5;
  int max_surfaces = 64;
};

// Input: mesh, a closed, outward-oriented part mesh (mm) in any frame.
// Output: its exterior planar surfaces in the same frame: faces grown into planar regions (CGAL
// region growing, least-squares plane fit), interior regions dropped, and regions on the same
// plane with the same normal merged into one surface (so a slotted face is one surface), regions
// below min_area_fraction of the mesh's area or narrower than min_width_mm dropped and at most
// max_surfaces kept. Ordered by
// decreasing area, then by centroid, so the result does not depend on face order.
std::vector<PlanarSurface> segment_planar_surfaces(const TriangleMesh& mesh,
                                                   const SurfaceSegmentationOptions& options = {});

// Both kinds of region: the exterior surfaces above, and the interior ones (walls of slots,
// grooves, notches, mortises and bores), merged, ordered and bounded alike. Nothing rests on an
// interior region unless a part is inside the cavity: derive_assembly_geometry keeps those another
// part touches.
struct PlanarRegions {
  std::vector<PlanarSurface> exterior;
  std::vector<PlanarSurface> interior;
};
PlanarRegions segment_planar_regions(const TriangleMesh& mesh, const SurfaceSegmentationOptions& options = {});

}  // namespace feasiflow::geometry
