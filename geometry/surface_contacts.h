// find_surface_contacts: face-to-face contacts between planar surfaces of different parts.
#pragma once

#include <vector>

#include "geometry/planar_surface.h"

namespace feasiflow::geometry {

struct SurfaceContact {
  int surface_a = -1;     // index into the surface list, surface_a < surface_b
  int surface_b = -1;
  double gap_mm = 0.0;    // signed distance from a's plane to b's centroid along a's normal
  double area_mm2 = 0.0;  // area of the overlap of the two surfaces projected onto a's plane
};

struct ContactOptions {
  double max_gap_mm = 0.5;        // |gap| at most this
  double max_angle_deg = 2.0;     // normals anti-parallel within this angle
  double min_area_mm2 = 1e-3;     // smaller overlaps are touching edges, not contacts
};

// Inputs: surfaces (world frame, mm); part_of_surface[i], the part that surface i belongs to.
// Output: every pair (a, b) of surfaces of different parts whose planes are anti-parallel, whose
// gap is within tolerance and whose projected polygons overlap, with the exact overlap area (the
// sum of pairwise convex triangle intersections, as a surface's triangles do not overlap).
// Sorted by (surface_a, surface_b).
std::vector<SurfaceContact> find_surface_contacts(const std::vector<PlanarSurface>& surfaces,
                                                  const std::vector<int>& part_of_surface,
                                                  const ContactOptions& options = {});

// Area (mm²) of the overlap of surfaces a and b, both projected onto the plane of a.
double projected_overlap_area(const PlanarSurface& a, const PlanarSurface& b);

}  // namespace feasiflow::geometry
