// Internal to geometry/: faces grown into planar regions.
#pragma once

#include <cstddef>
#include <vector>

#include "geometry/internal/face_adjacency.h"
#include "geometry/triangle_mesh.h"

namespace feasiflow::geometry {

// Input: mesh (mm), its face adjacency; max_plane_distance_mm, the farthest a face's vertex may lie
// from its region's plane; max_normal_angle_deg, the most a face's normal may turn from that plane's
// normal (oriented: faces facing the other way never join).
// Output: the regions, each a sorted list of face indices; every face of non-zero area is in
// exactly one region, faces of zero area in none.
// Least-squares plane fit region growing: a region grows from a seed over shared edges, ring by
// ring, and after each ring its plane is refitted to the vertices of all its faces (from running
// sums, so a ring costs its own faces only). Seeds are taken flattest first (the smallest turn to
// a neighbour), then the largest, then by centroid — so the regions do not depend on face order.
std::vector<std::vector<std::size_t>> grow_planar_regions(const TriangleMesh& mesh, const FaceAdjacency& adjacency,
                                                          double max_plane_distance_mm, double max_normal_angle_deg);

}  // namespace feasiflow::geometry
