// find_surface_contacts: face-to-face contacts between surfaces of different parts — planar faces
// resting on each other, and curved patches against planar or curved ones (a tube on a plate, a
// dowel in its hole).
#pragma once

#include <vector>

#include "geometry/surface.h"

namespace feasiflow::geometry {

struct SurfaceContact {
  int surface_a = -1;     // index into the surface list, surface_a < surface_b
  int surface_b = -1;
  // Planar pair: signed distance from a's plane to b's centroid along a's normal. With a curved
  // patch: the area-weighted mean signed distance across the touching facets (negative: overlap).
  double gap_mm = 0.0;
  // Planar pair: area of the overlap of the two surfaces projected onto a's plane. With a curved
  // patch: the area of the curved side's facets that touch the other surface (both curved: the
  // smaller of the two sides' areas).
  double area_mm2 = 0.0;
};

struct ContactOptions {
  double max_gap_mm = 0.5;        // |gap| at most this
  double max_angle_deg = 2.0;     // normals anti-parallel within this angle
  // Facets facing each other across a contact of tessellated curved surfaces are anti-parallel only
  // within the tessellation's step (a 24-gon hole's facets turn by 15°).
  double max_curved_angle_deg = 20.0;
  double min_area_mm2 = 1e-3;     // smaller overlaps are touching edges, not contacts
};

// Inputs: surfaces (world frame, mm); part_of_surface[i], the part that surface i belongs to.
// Output: every pair (a, b) of surfaces of different parts in contact, sorted by (surface_a,
// surface_b). Two planar surfaces touch when their planes are anti-parallel, the gap is within
// tolerance and their projected polygons overlap: the exact overlap area (the sum of pairwise convex
// triangle intersections, as a surface's triangles do not overlap). With a curved patch, a facet
// touches when the other surface's closest point lies within max_gap_mm of its centroid and the
// facet there faces it within max_curved_angle_deg (CGAL AABB-tree closest-point queries).
std::vector<SurfaceContact> find_surface_contacts(const std::vector<Surface>& surfaces,
                                                  const std::vector<int>& part_of_surface,
                                                  const ContactOptions& options = {});

// Area (mm²) of the overlap of surfaces a and b, both projected onto the plane of a.
double projected_overlap_area(const Surface& a, const Surface& b);

}  // namespace feasiflow::geometry
