// The part catalog: procedural meshes of the paper's parts (item 40×40 aluminium profiles of 200 and
// 300 mm, and the 40×40×40 angle bracket), all in mm, closed and outward-oriented.
//
// Frames (documented here once; the samples, the generator and the GRACE importer rely on them):
// - profile_<L>: the profile axis is x, x ∈ [-L/2, L/2]; cross-section y ∈ [-20, 20], z ∈ [0, 40],
//   so a profile with the identity pose lies on the table (z = 0) centred on the origin. Each long
//   face has an 8 mm T-slot (opening 8 mm, lip 4.5 mm thick, undercut 16 mm wide and 5 mm deep);
//   the centre bore has a 6.8 mm diameter (16-gon).
// - angle_bracket: an L of 4 mm walls standing on the table, z ∈ [0, 40]; the outer faces lie on
//   the planes x = 0 and y = 0, legs reach to x = 40 and y = 40. The outer corner is the origin.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.h"

namespace feasiflow::samples {

// A profile of length_mm with its grooves and bore.
geometry::TriangleMesh make_profile_mesh(double length_mm);

// The angle bracket.
geometry::TriangleMesh make_angle_bracket_mesh();

struct CatalogPart {
  std::string type;        // a name of common::part_types()
  std::string file_name;   // catalog_mesh_file_name(type)
  geometry::TriangleMesh mesh;
};

// The file name of a type's mesh in a catalog folder: "<type>.obj".
std::string catalog_mesh_file_name(const std::string& type);

// All catalog parts, in the type order of common::part_types().
std::vector<CatalogPart> part_catalog();

// Writes every catalog part as OBJ into folder (created if needed), each file atomically.
// Returns the written paths.
std::vector<std::filesystem::path> write_part_catalog(const std::filesystem::path& folder);

}  // namespace feasiflow::samples
