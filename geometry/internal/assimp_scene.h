// Internal to geometry/: reading a file with assimp and turning triangle soups into clean meshes,
// shared by load_mesh (one mesh per file) and import_scene (one part per scene node).
#pragma once

#include <assimp/scene.h>

#include <Eigen/Core>
#include <array>
#include <assimp/Importer.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.h"

namespace feasiflow::geometry {

// The file's scene: triangles only (points and lines dropped, polygons triangulated), identical
// vertices joined, node transforms baked into the vertices when pretransform. The scene lives as
// long as importer. Throws InputError naming the file when it is missing or unreadable, or holds no
// mesh.
const aiScene* read_assimp_scene(Assimp::Importer& importer, const std::filesystem::path& file, bool pretransform);

// Appends mesh's vertices, each mapped by linear_to_mm (file coordinates to mm: a scale, perhaps
// with a node's scale, shear or mirror), to points and its triangles (faces of three corners) to
// triangles, their indices shifted past the points already there. Throws InputError(file,
// "<field>, vertex <v>") for a coordinate that is NaN or Inf (field may be empty).
void append_assimp_mesh(const aiMesh& mesh, const Eigen::Matrix3d& linear_to_mm, const std::filesystem::path& file, const std::string& field,
                        std::vector<std::array<double, 3>>& points, std::vector<std::array<std::size_t, 3>>& triangles);

// A triangle soup (mm) as a clean mesh: duplicate points merged, degenerate faces dropped (CGAL
// polygon-soup repair), faces oriented consistently and, when the mesh is closed, outward. Throws
// InputError(file, field) when a face refers to a vertex the soup lacks, or no triangle is left.
TriangleMesh mesh_from_soup(std::vector<std::array<double, 3>> points, std::vector<std::array<std::size_t, 3>> triangles,
                            const std::filesystem::path& file, const std::string& field);

}  // namespace feasiflow::geometry
