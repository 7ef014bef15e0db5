// The shipped part catalogs, made procedurally: "aluminium-profiles", the paper's parts (item 40×40
// aluminium profiles of 200 and 300 mm, and the 40×40×40 angle bracket), built in
// (common::builtin_part_catalog); and "flat-pack", furniture boards of 18 mm chipboard with glued
// corner blocks. All meshes in mm, closed and outward-oriented.
//
// Frames (documented here once; the samples, the generator and the GRACE importer rely on them):
// - profile_<L>: the profile axis is x, x ∈ [-L/2, L/2]; cross-section y ∈ [-20, 20], z ∈ [0, 40],
//   so a profile with the identity pose lies on the table (z = 0) centred on the origin. Each long
//   face has an 8 mm T-slot (opening 8 mm, lip 4.5 mm thick, undercut 16 mm wide and 5 mm deep);
//   the centre bore has a 6.8 mm diameter (16-gon).
// - angle_bracket: an L of 4 mm walls standing on the table, z ∈ [0, 40]; the outer faces lie on
//   the planes x = 0 and y = 0, legs reach to x = 40 and y = 40. The outer corner is the origin.
// - flat-pack side_panel_<L>: a board standing on its long edge, x ∈ [-L/2, L/2], y ∈ [-9, 9],
//   z ∈ [0, 200]; shelf_board_400: a board lying flat, x ∈ [-200, 200], y ∈ [-75, 75], z ∈ [0, 18];
//   corner_block: a 30 mm cube, [0, 30]³, glued into the inner corner of two panels (a connector).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "common/part_types.h"
#include "geometry/triangle_mesh.h"

namespace feasiflow::samples {

// A profile of length_mm with its grooves and bore.
geometry::TriangleMesh make_profile_mesh(double length_mm);

// The angle bracket.
geometry::TriangleMesh make_angle_bracket_mesh();

struct CatalogPart {
  std::string type;        // a type name of its catalog
  std::string file_name;   // catalog_mesh_file_name(type)
  geometry::TriangleMesh mesh;
};

// The file name of a type's mesh in a catalog folder: "<type>.obj".
std::string catalog_mesh_file_name(const std::string& type);

// All parts of the built-in catalog, in its type order.
std::vector<CatalogPart> part_catalog();

// Writes every part of the built-in catalog as OBJ, and its catalog.json, into folder (created if
// needed), each file atomically. Returns the written paths.
std::vector<std::filesystem::path> write_part_catalog(const std::filesystem::path& folder);

// The names of the shipped catalogs: "aluminium-profiles", "flat-pack".
std::vector<std::string> shipped_catalog_names();
// The flat-pack catalog's description (mesh paths "<type>.obj", no folder).
common::PartCatalog flat_pack_catalog();
// Writes the named shipped catalog (meshes and catalog.json) into folder, as write_part_catalog.
// Throws std::invalid_argument for another name.
std::vector<std::filesystem::path> write_shipped_catalog(const std::string& name, const std::filesystem::path& folder);

}  // namespace feasiflow::samples
