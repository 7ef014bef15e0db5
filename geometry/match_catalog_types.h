// match_catalog_types: gives each part of an imported CAD scene the catalog type whose mesh it is,
// up to a rigid motion, so that a model trained on the catalog can score the design.
#pragma once

#include <string>
#include <vector>

#include "common/part_types.h"
#include "geometry/import_scene.h"

namespace feasiflow::geometry {

struct CatalogTypeMatch {
  std::string part_id;
  std::string type;             // the matched catalog type; empty when none is within the tolerance
  double deviation_mm = 0.0;    // the match's deviation (fit_rigidly), or the nearest type's when none matched
  std::string nearest_type;     // when none matched: the type that came closest, empty when none is of the same size
  bool mirror_image = false;    // when none matched: the part is nearest_type's mirror image (within the tolerance)
};

// Inputs: scene, as import_scene gives it (part-frame meshes in mm); catalog, whose type meshes are
// read in the catalog's units; tolerance_mm (> 0), the largest deviation counted as the same mesh.
// Output: one match per part, in part order. Each matched part of scene gets the type's name, the
// type's mesh (in mm, as meshes/catalog/<type>.obj) and the pose that puts that mesh where the
// part's own mesh was (pose · fit); a part that matches none keeps its mesh and an empty type.
// Parts that share a mesh are fitted once. Throws InputError naming the catalog's mesh file when
// one cannot be read or holds no triangle of non-zero area.
std::vector<CatalogTypeMatch> match_catalog_types(ImportedScene& scene, const common::PartCatalog& catalog, double tolerance_mm);

}  // namespace feasiflow::geometry
