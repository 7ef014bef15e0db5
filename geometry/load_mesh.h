// load_mesh: read a triangle mesh from any format assimp reads (OBJ, STL, PLY, glTF/GLB, OFF, 3MF…).
#pragma once

#include <filesystem>

#include "geometry/triangle_mesh.h"

namespace feasiflow::geometry {

// Inputs: file, a mesh file; scale, the factor from the file's length unit to mm.
// Output: every triangle of every mesh in the file's scene, scene-graph transforms applied,
// duplicate points merged and degenerate faces dropped (CGAL polygon-soup repair), faces oriented
// consistently and, when the mesh is closed, outward.
// Throws InputError naming the file when it is missing or unreadable, holds no triangle, or has a
// NaN/Inf coordinate.
TriangleMesh load_mesh(const std::filesystem::path& file, double scale = 1.0);

}  // namespace feasiflow::geometry
