// find_surface_contacts: face-to-face contacts between surfaces of different parts — planar faces
// resting on each other, and curved patches against planar or curved ones (a tube on a plate, a
// dowel in its hole).
#pragma once

#include <array>
#include <cstddef>
#include <memory>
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

// Identifies a surface's triangles exactly, for SurfaceContactMemo: where they come from (a
// segmented mesh, the surface's number in it) and the pose (3×4, bit for bit) that placed them.
// The caller guarantees that equal keys mean equal surfaces.
struct SurfaceKey {
  const void* source = nullptr;
  int index = 0;
  std::array<double, 12> pose{};
  bool operator==(const SurfaceKey& o) const;
};

// find_surface_contacts' answers per pair of planar surfaces and per curved surface with its list
// of candidate surfaces, by key, for calls on designs that share surfaces at the same poses (the
// one-part moves of a design, the probes of a counterfactual search): a pair of surfaces that did
// not move is not measured again. Answers never depend on what the memo holds; it is cleared past
// max_entries and when the contact options change. Not thread-safe.
class SurfaceContactMemo {
 public:
  explicit SurfaceContactMemo(std::size_t max_entries = 200000);
  ~SurfaceContactMemo();
  SurfaceContactMemo(const SurfaceContactMemo&) = delete;
  SurfaceContactMemo& operator=(const SurfaceContactMemo&) = delete;
  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

// The same as find_surface_contacts above, equal to it, with keys[i] the key of surfaces[i].
std::vector<SurfaceContact> find_surface_contacts(const std::vector<Surface>& surfaces,
                                                  const std::vector<int>& part_of_surface,
                                                  const ContactOptions& options, const std::vector<SurfaceKey>& keys,
                                                  SurfaceContactMemo& memo);

// Area (mm²) of the overlap of surfaces a and b, both projected onto the plane of a.
double projected_overlap_area(const Surface& a, const Surface& b);

// The same overlap as convex pieces (the pairwise intersections of their triangles), each a
// counter-clockwise polygon of corners on a's plane (world, mm).
std::vector<std::vector<Eigen::Vector3d>> projected_overlap_pieces(const Surface& a, const Surface& b);

// A point of a contact region with the contact's normal there: unit, pointing out of the first
// surface's part into the second's (the direction in which the first part pushes the second).
struct ContactPoint {
  Eigen::Vector3d point_mm;
  Eigen::Vector3d normal;
};

// The points that span the contact of surfaces a and b, for force and friction analysis (any
// pressure over the region is a combination of forces at them). Two planar surfaces: the corners of
// the convex hull of their projected overlap, on a's plane, with a's normal. With a curved patch:
// the corners of its facets that touch the other surface (as find_surface_contacts decides, with
// options' gap and angle), each with its facet's normal turned from a to b. Empty when they do not
// touch.
std::vector<ContactPoint> contact_patch(const Surface& a, const Surface& b, const ContactOptions& options = {});

}  // namespace feasiflow::geometry
