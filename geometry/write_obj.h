// write_obj: a triangle mesh as a Wavefront OBJ file.
#pragma once

#include <filesystem>
#include <string>

#include "geometry/triangle_mesh.h"

namespace feasiflow::geometry {

// Writes mesh (vertices in mm, 10 significant digits, and triangles) to file atomically, with
// comment as its first line.
void write_obj(const TriangleMesh& mesh, const std::filesystem::path& file, const std::string& comment);

}  // namespace feasiflow::geometry
