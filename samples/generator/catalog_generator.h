// generate_catalog_assembly: a random connected design of any part catalog's parts, made by mating
// the solid sides of their bounding boxes: a member beside another (end to side, side by side, end
// to end, with the mate's position on the catalog's grid or at a small gap beside a part already on
// that face), a member on top of a ground-layer member (a second layer), and a connector or fastener
// in the corner where two ground members meet, against both. Parts turn only about the vertical
// axis (quarter turns): the catalog's frames say which way is up. A side of a part's box is solid
// when the mesh's faces cover at least half of it (an L bracket's outer faces are, its leg ends are
// not), so that a mate is a face contact and not an edge. Parts never overlap (their boxes do not);
// every part touches the structure. With a base type in the catalog, the first part is a base and
// the ground layer stands on it. The design carries no label: labels come from the planner.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/part_types.h"
#include "geometry/assembly.h"
#include "samples/generator/assembly_generator.h"

namespace feasiflow::samples {

// Version of the catalog generator's rules, recorded in its data sets.
constexpr const char* kCatalogGeneratorVersion = "3";

// A part type as the generator sees it: its bounding box in its own frame (mm) and how much of each
// box side (−x, +x, −y, +y, −z, +z) the mesh's faces cover (0–1).
struct CatalogPartShape {
  std::string type;
  common::PartRole role = common::PartRole::member;
  std::string mesh_file_name;  // the mesh's file name in a data set's parts/ folder
  Eigen::AlignedBox3d box;
  std::array<double, 6> side_coverage{};
};

// The shapes of the catalog's types in mm (its meshes scaled by its units), each mesh read once
// (load_mesh). Throws InputError naming the catalog's mesh for a mesh that cannot be read, and when
// the catalog has no member type.
std::vector<CatalogPartShape> catalog_part_shapes(const common::PartCatalog& catalog);

// The file name of a type's mesh in a data set's parts/ folder: its own, or for a catalog whose
// meshes are not in mm "<stem>.mm.obj", the mesh converted to mm.
std::string dataset_mesh_name(const common::PartCatalog& catalog, const common::PartType& type);

// Inputs: the shapes (catalog_part_shapes), the grid step grid_mm (PartCatalog::grid_mm), n_parts ≥ 1,
// seed (the same seed gives the same design), mesh_folder_ref (the path from the assembly folder to
// the meshes, e.g. "../parts"). Output: the Assembly named name, parts "m<i>" (members), "c<i>"
// (connectors and fasteners), "base<i>".
geometry::Assembly generate_catalog_assembly(const std::vector<CatalogPartShape>& shapes, double grid_mm, int n_parts, std::uint64_t seed,
                                             const std::string& name, const std::string& mesh_folder_ref,
                                             const GeneratorOptions& options = {});

}  // namespace feasiflow::samples
