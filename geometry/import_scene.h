// import_scene: a CAD export (a multi-body scene file, or a folder of meshes placed in one world
// frame) as an Assembly of parts with their meshes and poses.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/assembly.h"
#include "geometry/triangle_mesh.h"

namespace feasiflow::geometry {

enum class UpAxis { x, y, z };  // the file's axis that points up (becomes +z)

struct SceneImportOptions {
  double scale_to_mm = 1.0;  // the file's length unit in mm (1000 for m, 25.4 for inches)
  UpAxis up = UpAxis::z;
};

struct ImportedScene {
  Assembly assembly;                 // parts (ids from node or file names, made unique), poses in mm; units "mm"
  std::vector<TriangleMesh> meshes;  // part-frame meshes (mm), one per distinct mesh
  std::vector<int> mesh_of_part;     // parts[i] uses meshes[mesh_of_part[i]]
};

// Inputs: path, a scene file any format assimp reads (glTF/GLB, OBJ with objects or groups, 3MF,
// COLLADA, FBX…) or a folder of such files; name, the assembly's name.
// Output, for a file: one part per scene node that holds meshes, its pose the rigid part of the
// node's world transform (scale and shear, and a mirror, stay in the part's mesh), so parts that
// instance one mesh share it. For a folder: one part per mesh file (in file-name order), the file's
// triangles in the world frame, identity pose. Poses are then turned so that options.up is +z.
// Throws InputError naming the file for an unreadable file, a folder without meshes, a non-finite
// coordinate or transform.
ImportedScene import_scene(const std::filesystem::path& path, const std::string& name, const SceneImportOptions& options = {});

// Is path a glTF/GLB file, or a folder whose mesh files are all glTF/GLB? (glTF's unit is the metre.)
bool holds_only_gltf(const std::filesystem::path& path);

// Writes scene to folder: each part's mesh at its mesh_ref (meshes/<part id>.obj, or
// meshes/catalog/<type>.obj after match_catalog_types; shared meshes once) and assembly.json,
// which read_assembly reads back into scene.assembly.
void write_imported_scene(const ImportedScene& scene, const std::filesystem::path& folder);

}  // namespace feasiflow::geometry
