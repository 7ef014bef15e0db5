// Part catalogs: the part types a design may use, each with its mesh and its role. A catalog is a
// file, catalog.json (format in docs/design.md), read by read_part_catalog; the paper's catalog of
// item 40×40 aluminium profiles (200 and 300 mm) and the 40×40×40 angle bracket is built in
// (builtin_part_catalog) and shipped as such a file (samples/data/parts/catalog.json). A data set
// and a model carry the catalog they were made with; everything that knows part types (the
// encoder's type features, the planner's connectors, the renders' colours, the generator) reads
// them from that catalog.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace feasiflow::common {

// What a part does in an assembly, for the planner and the generator.
enum class PartRole {
  member,     // a structural part (profile, panel, beam): placed, held, fastened by others
  connector,  // fastens the members it touches (bracket, plate, corner block)
  fastener,   // fastens like a connector, but goes into a member (dowel, bolt); placed by a mate too
  base,       // a base plate: members stand on it, it is never placed on anything
};

std::string to_string(PartRole role);
// The role called name ("member", "connector", "fastener", "base"), or nothing.
std::optional<PartRole> part_role_from_string(const std::string& name);
// Connectors and fasteners both fasten what they touch.
inline bool fastens(PartRole role) { return role == PartRole::connector || role == PartRole::fastener; }

struct PartType {
  std::string name;               // as in assembly.json's "type": [a-z0-9_], 1–64 characters
  PartRole role = PartRole::member;
  std::string mesh;               // its mesh file, relative to the catalog's folder (any format load_mesh reads)
  int colour = 5;                 // palette index of its renders (reports/colours.h), 0–7
  std::string grace_name;         // the paper's raw data only: the type's name there, e.g. "item_profile_200"
  int grace_surface_count = 0;    // the paper's raw data only: its surfaces in distances.csv
};

struct PartCatalog {
  std::string name;                 // e.g. "aluminium-profiles"
  std::vector<PartType> types;      // in type-id order (the encoder's one-hot columns)
  std::filesystem::path folder;     // where the mesh paths start (the catalog file's folder)
  double grid_mm = 20.0;            // the generator's step along a mating face
  // The unit of the mesh files' coordinates, as in assembly.json: "mm" (the default), "cm" or "m".
  // A data set holds its catalog's meshes in mm (converted when copied).
  std::string units = "mm";
  double mesh_scale_to_mm = 1.0;

  std::vector<std::string> type_names() const;
  // The type called name, or nullptr.
  const PartType* find(const std::string& name) const;
  // Index of the type called name in types, or nothing.
  std::optional<int> type_id(const std::string& name) const;
  // The names of the types of one role, in type-id order.
  std::vector<std::string> names_with_role(PartRole role) const;
  // The names of the types that fasten what they touch (connectors and fasteners).
  std::vector<std::string> fastening_names() const;
  // The mesh file of a type: folder / mesh.
  std::filesystem::path mesh_file(const PartType& type) const;
};

// The paper's catalog, with meshes "<type>.obj" (written by samples::write_part_catalog) and no folder.
const PartCatalog& builtin_part_catalog();

// The catalog's file form (catalog.json), and back. Reading checks the format, every field and that
// every mesh file exists; errors are InputError(file, field, …). to_json writes mesh paths as given.
nlohmann::json part_catalog_to_json(const PartCatalog& catalog);
PartCatalog part_catalog_from_json(const nlohmann::json& doc, const std::string& file, const std::filesystem::path& folder);
PartCatalog read_part_catalog(const std::filesystem::path& file);

// The type whose raw-data name is grace_name in the built-in catalog, or nullptr.
const PartType* part_type_of_grace_name(const std::string& grace_name);

// The built-in types by name, so that code never spells a type out.
namespace part_type {
inline const std::string profile_200 = "profile_200";
inline const std::string profile_300 = "profile_300";
inline const std::string angle_bracket = "angle_bracket";
}  // namespace part_type

}  // namespace feasiflow::common
