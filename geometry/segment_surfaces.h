// segment_surfaces: split a part's mesh into its surfaces — planar faces and curved patches —
// exterior and interior.
#pragma once

#include <vector>

#include "geometry/surface.h"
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
  // The facets in no planar surface (fillets, cylinders, bores, narrow chamfers) are grown into
  // curved patches: a facet joins its neighbour's patch when their normals differ by at most
  // max_patch_bend_deg (a sharper crease is an edge of the part), and no facet of a patch turns
  // more than max_patch_spread_deg from the patch's first, largest facet — so a cylinder becomes a
  // few sectors, each with a meaningful mean normal. Exterior patches smaller than
  // min_area_fraction go; interior ones (a bore's sectors) stay, as a dowel may fill the bore.
  double max_patch_bend_deg = 30.0;
  double max_patch_spread_deg = 50.0;
};

// Both kinds of surface of a part. Interior ones are walls of slots, grooves, notches, mortises and
// bores: nothing rests on them unless a part is inside the cavity, and derive_assembly_geometry keeps
// those another part touches.
struct SegmentedSurfaces {
  std::vector<Surface> exterior;
  std::vector<Surface> interior;
};

// Input: mesh, a closed, outward-oriented part mesh (mm) in any frame.
// Output: its surfaces in the same frame. Faces are grown into planar regions (region growing with a
// least-squares plane fit); regions below min_area_fraction of the mesh's area or narrower than
// min_width_mm are no planar surfaces, and their facets are grown into curved patches instead.
// Each region is exterior or interior by what its sample points see along the outward normal;
// planar regions on one plane with one normal are merged into one surface (so a slotted face is
// one surface). Each list is ordered by decreasing area, then by centroid (so the result does not
// depend on face order), and holds at most max_surfaces.
SegmentedSurfaces segment_surfaces(const TriangleMesh& mesh, const SurfaceSegmentationOptions& options = {});

}  // namespace feasiflow::geometry
