#include "geometry/load_mesh.h"

#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <assimp/Importer.hpp>
#include <cmath>
#include <fstream>
#include <vector>

#include "common/input_error.h"
#include "geometry/internal/cgal_surface_mesh.h"

namespace feasiflow::geometry {

using common::InputError;

namespace PMP = CGAL::Polygon_mesh_processing;

SurfaceMesh to_surface_mesh(const TriangleMesh& mesh) {
  SurfaceMesh out;
  std::vector<SurfaceMesh::Vertex_index> handles(mesh.vertices_mm.rows());
  for (Eigen::Index v = 0; v < mesh.vertices_mm.rows(); ++v) {
    handles[v] = out.add_vertex(
        CgalPoint(mesh.vertices_mm(v, 0), mesh.vertices_mm(v, 1), mesh.vertices_mm(v, 2)));
  }
  for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f) {
    out.add_face(handles[mesh.faces(f, 0)], handles[mesh.faces(f, 1)], handles[mesh.faces(f, 2)]);
  }
  return out;
}

TriangleMesh to_triangle_mesh(const SurfaceMesh& mesh) {
  TriangleMesh out;
  out.vertices_mm.resize(mesh.number_of_vertices(), 3);
  std::vector<int> index(mesh.num_vertices(), -1);
  int next = 0;
  for (auto v : mesh.vertices()) {
    const CgalPoint& p = mesh.point(v);
    out.vertices_mm.row(next) << p.x(), p.y(), p.z();
    index[v.idx()] = next++;
  }
  out.faces.resize(mesh.number_of_faces(), 3);
  int f_out = 0;
  for (auto f : mesh.faces()) {
    int corner = 0;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      out.faces(f_out, corner++) = index[v.idx()];
    }
    ++f_out;
  }
  return out;
}

namespace {

// assimp 5.2's PLY reader never returns on a header without "end_header"; refuse such files first.
void check_ply_header(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string head(1 << 16, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.rfind("ply", 0) != 0 || head.find("end_header") == std::string::npos) {
    throw InputError(file.string(), "", "cannot read mesh: PLY header without 'ply' … 'end_header'");
  }
}

}  // namespace

TriangleMesh load_mesh(const std::filesystem::path& file, double scale) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(name, "", "mesh file not found");
  }
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), ::tolower);
  if (extension == ".ply") check_ply_header(file);
  Assimp::Importer importer;
  // Points and lines are dropped; polygons become triangles; node transforms are baked in.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      name, aiProcess_Triangulate | aiProcess_PreTransformVertices | aiProcess_SortByPType |
                aiProcess_JoinIdenticalVertices);
  if (scene == nullptr || scene->mNumMeshes == 0) {
    throw InputError(name, "", std::string("cannot read mesh: ") +
                                   (scene == nullptr ? importer.GetErrorString() : "no meshes"));
  }

  std::vector<CgalPoint> points;
  std::vector<std::array<std::size_t, 3>> triangles;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    const std::size_t base = points.size();
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        throw InputError(name, "vertex " + std::to_string(v), "coordinate is NaN or Inf");
      }
      points.emplace_back(scale * p.x, scale * p.y, scale * p.z);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  if (triangles.empty()) throw InputError(name, "", "mesh has no triangles");

  PMP::repair_polygon_soup(points, triangles);
  if (triangles.empty()) throw InputError(name, "", "mesh has only degenerate triangles");
  PMP::orient_polygon_soup(points, triangles);
  SurfaceMesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, triangles, mesh);
  if (CGAL::is_closed(mesh)) PMP::orient_to_bound_a_volume(mesh);
  return to_triangle_mesh(mesh);
}

}  // namespace feasiflow::geometry
