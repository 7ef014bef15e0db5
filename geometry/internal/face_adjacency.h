// Internal to geometry/: which faces of a triangle mesh share an edge.
#pragma once

#include <cstddef>
#include <vector>

#include "geometry/triangle_mesh.h"

namespace feasiflow::geometry {

// The faces across each face's edges, in compressed rows: the neighbours of face f are
// neighbours[offsets[f]] … neighbours[offsets[f + 1] − 1], in increasing order. Faces sharing an
// undirected edge are neighbours however many share it (a non-manifold edge joins them all), so the
// result needs no manifold mesh and does not depend on the order of a face's corners.
struct FaceAdjacency {
  std::vector<std::size_t> offsets;     // #F + 1
  std::vector<std::size_t> neighbours;  // all neighbour lists, one after another
};

// Input: mesh (#F×3 faces). Output: its face adjacency, O(#F log #F).
FaceAdjacency face_adjacency(const TriangleMesh& mesh);

}  // namespace feasiflow::geometry
