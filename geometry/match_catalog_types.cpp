#include "geometry/match_catalog_types.h"

#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "common/input_error.h"
#include "geometry/load_mesh.h"
#include "geometry/rigid_mesh_fit.h"

namespace feasiflow::geometry {

namespace {

// mesh reflected in its xy plane, faces turned so that they still face outward.
TriangleMesh mirrored(TriangleMesh mesh) {
  mesh.vertices_mm.col(2) *= -1.0;
  mesh.faces.col(1).swap(mesh.faces.col(2));
  return mesh;
}

// A fit this close is the type's mesh: no other start needs trying.
constexpr double kGoodEnough = 0.1;  // of the tolerance

bool has_area(const TriangleMesh& mesh) { return surface_area(mesh) > 0.0; }

struct TypeShape {
  TriangleMesh mesh;
  RigidShape shape;
  std::optional<RigidShape> mirror;  // made when first needed
};

}  // namespace

std::vector<CatalogTypeMatch> match_catalog_types(ImportedScene& scene, const common::PartCatalog& catalog, double tolerance_mm) {
  std::vector<TypeShape> types;
  types.reserve(catalog.types.size());
  for (const common::PartType& t : catalog.types) {
    const std::filesystem::path file = catalog.mesh_file(t);
    TriangleMesh mesh = load_mesh(file, catalog.mesh_scale_to_mm);
    if (!has_area(mesh)) throw common::InputError(file.string(), "", "the mesh of catalog type '" + t.name + "' has no triangle of non-zero area");
    RigidShape shape(mesh);
    types.push_back({std::move(mesh), std::move(shape), std::nullopt});
  }

  struct MeshResult {
    CatalogTypeMatch match;
    Eigen::Isometry3d fit = Eigen::Isometry3d::Identity();
    int type = -1;
  };
  std::map<int, MeshResult> by_mesh;
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    MeshResult result;
    result.match.deviation_mm = std::numeric_limits<double>::infinity();
    if (!has_area(scene.meshes[m])) {
      by_mesh[static_cast<int>(m)] = result;
      continue;
    }
    const RigidShape shape(scene.meshes[m]);
    for (std::size_t t = 0; t < types.size(); ++t) {
      const RigidFit fit = fit_rigidly(shape, types[t].shape, kGoodEnough * tolerance_mm);
      if (fit.deviation_mm < result.match.deviation_mm) {
        result.match.deviation_mm = fit.deviation_mm;
        result.match.nearest_type = catalog.types[t].name;
        result.fit = fit.reference_to_mesh;
        result.type = static_cast<int>(t);
      }
    }
    if (result.type >= 0 && result.match.deviation_mm <= tolerance_mm) {
      result.match.type = result.match.nearest_type;
      result.match.nearest_type.clear();
    } else {
      result.type = -1;
      // Not a type itself: perhaps one's mirror image (a left part where the catalog has the right).
      for (std::size_t t = 0; t < types.size() && !result.match.mirror_image; ++t) {
        if (!types[t].mirror) types[t].mirror.emplace(mirrored(types[t].mesh));
        const RigidFit fit = fit_rigidly(shape, *types[t].mirror, kGoodEnough * tolerance_mm);
        if (fit.deviation_mm <= tolerance_mm) {
          result.match.mirror_image = true;
          result.match.nearest_type = catalog.types[t].name;
          result.match.deviation_mm = fit.deviation_mm;
        }
      }
    }
    if (!std::isfinite(result.match.deviation_mm)) result.match.nearest_type.clear();
    by_mesh[static_cast<int>(m)] = result;
  }

  // Matched parts take the type's mesh, one per type, appended after the scene's own.
  std::map<int, int> mesh_of_type;
  std::vector<CatalogTypeMatch> matches;
  for (std::size_t i = 0; i < scene.assembly.parts.size(); ++i) {
    AssemblyPart& part = scene.assembly.parts[i];
    const MeshResult& result = by_mesh.at(scene.mesh_of_part[i]);
    CatalogTypeMatch match = result.match;
    match.part_id = part.id;
    matches.push_back(match);
    if (result.type < 0) continue;
    const auto [it, added] = mesh_of_type.emplace(result.type, static_cast<int>(scene.meshes.size()));
    if (added) scene.meshes.push_back(types[static_cast<std::size_t>(result.type)].mesh);
    part.type = match.type;
    part.pose = part.pose * result.fit;
    part.mesh_ref = "meshes/catalog/" + match.type + ".obj";
    scene.mesh_of_part[i] = it->second;
  }
  return matches;
}

}  // namespace feasiflow::geometry
