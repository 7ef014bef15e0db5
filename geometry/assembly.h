// Assembly: a design as the user writes it in assembly.json (parts, meshes, poses, optional label).
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace feasiflow::geometry {

struct AssemblyPart {
  std::string id;                     // unique within the assembly
  std::string type;                   // catalog type ("profile_200"…), empty when unknown
  std::filesystem::path mesh_file;    // absolute or relative to the current directory
  std::string mesh_ref;               // the mesh path exactly as written in assembly.json
  Eigen::Isometry3d pose;             // part frame → world (translation in mm)
  // Placed first by the cell and held there (a base plate in its jig, a table slab): never grasped.
  bool fixture = false;
};

struct AssemblyLabel {
  bool feasible = false;
  std::vector<std::vector<std::string>> sequences;  // part ids in assembly order
  nlohmann::json reasons;                           // planner's reasons (free form), may be null
};

struct Assembly {
  std::string name;
  double mesh_scale_to_mm = 1.0;  // from the file's "units" to mm
  std::string units = "mm";
  std::vector<AssemblyPart> parts;
  // Height of the support plane (world z, mm) from the file's "table_z"; when absent, the design's
  // lowest point is the table (derive_assembly_geometry).
  std::optional<double> table_z_mm;
  std::optional<AssemblyLabel> label;
};

// Reads path (an assembly folder or its assembly.json) and validates it: schema and types, unique
// part ids, finite rigid 4×4 poses (orthonormal rotation, det +1, last row 0 0 0 1, within 1e-4;
// translations within kMaxCoordinateMm),
// label sequences naming known parts. Mesh files are resolved relative to the JSON file but not
// read here. Throws InputError naming the file and the field.
Assembly read_assembly(const std::filesystem::path& path);

// Coordinates farther than this from the origin (1 km) are refused, in poses and in meshes: assimp
// reads meshes and PCL samples surfaces in single precision, whose step there (0.06 mm) is already
// the size of the contact tolerances; a box 100 km out would lose its contacts.
constexpr double kMaxCoordinateMm = 1e6;

// Validates a 4×4 matrix as a rigid transform (finite, orthonormal rotation with det +1, last row
// 0 0 0 1, within 1e-4) and returns it; throws InputError(file, field) otherwise.
Eigen::Isometry3d rigid_transform_from_matrix(const Eigen::Matrix4d& m, const std::string& file,
                                              const std::string& field);

// Parses an already-loaded assembly.json document; file is used in error messages and to resolve
// mesh paths.
Assembly parse_assembly(const nlohmann::json& doc, const std::filesystem::path& file);

// The assembly.json document of assembly (mesh paths written as mesh_ref).
nlohmann::json assembly_to_json(const Assembly& assembly);

}  // namespace feasiflow::geometry
