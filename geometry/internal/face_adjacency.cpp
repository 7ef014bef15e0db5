#include "geometry/internal/face_adjacency.h"

#include <algorithm>
#include <tuple>

namespace feasiflow::geometry {

namespace {
constexpr std::size_t kMaxFacesOnEdge = 8;
}  // namespace

FaceAdjacency face_adjacency(const TriangleMesh& mesh) {
  const auto face_count = static_cast<std::size_t>(mesh.faces.rows());
  // Every edge as (lower vertex, higher vertex, face); sorted, the faces of one edge are adjacent.
  std::vector<std::tuple<int, int, std::size_t>> edges;
  edges.reserve(3 * face_count);
  for (std::size_t f = 0; f < face_count; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.faces(static_cast<Eigen::Index>(f), k), b = mesh.faces(static_cast<Eigen::Index>(f), (k + 1) % 3);
      if (a != b) edges.emplace_back(std::min(a, b), std::max(a, b), f);
    }
  }
  std::sort(edges.begin(), edges.end());
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t begin = 0; begin < edges.size();) {
    std::size_t end = begin + 1;
    while (end < edges.size() && std::get<0>(edges[end]) == std::get<0>(edges[begin]) &&
           std::get<1>(edges[end]) == std::get<1>(edges[begin])) {
      ++end;
    }
    // An edge of more than kMaxFacesOnEdge faces is no surface's inside: its faces stay apart, and
    // the pairs stay few on a hostile mesh (n faces on one edge would make n² pairs).
    for (std::size_t i = begin; end - begin <= kMaxFacesOnEdge && i < end; ++i) {
      for (std::size_t j = begin; j < end; ++j) {
        if (std::get<2>(edges[i]) != std::get<2>(edges[j])) pairs.emplace_back(std::get<2>(edges[i]), std::get<2>(edges[j]));
      }
    }
    begin = end;
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  FaceAdjacency out;
  out.offsets.assign(face_count + 1, 0);
  for (const auto& [f, g] : pairs) ++out.offsets[f + 1];
  for (std::size_t f = 0; f < face_count; ++f) out.offsets[f + 1] += out.offsets[f];
  out.neighbours.reserve(pairs.size());
  for (const auto& pair : pairs) out.neighbours.push_back(pair.second);
  return out;
}

}  // namespace feasiflow::geometry
