// Checks of a placed design's geometry: does it hold together, do its parts overlap. The planner's
// rules assume both; the generator and the counterfactual search keep to designs that pass them.
#pragma once

#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>

#include "geometry/assembly.h"
#include "geometry/assembly_geometry.h"
#include "geometry/swept_collision.h"

namespace feasiflow::geometry {

// Groups of parts connected by contacts (1: the structure holds together).
int contact_components(const AssemblyGeometry& geometry);

// Does any part overlap another by more than tolerance_mm (the planner's touching tolerance)?
// Exact on the meshes (SweptCollisionChecker with no motion).
bool parts_interpenetrate(const AssemblyGeometry& geometry, double tolerance_mm);

// The same test for many designs of shared meshes: each mesh's collision model (shrunk solid and
// bounding-volume hierarchy, in its part frame) is built once, on first use. Not thread-safe.
class InterpenetrationChecker {
 public:
  explicit InterpenetrationChecker(double tolerance_mm);
  ~InterpenetrationChecker();
  bool parts_interpenetrate(const AssemblyGeometry& geometry);

 private:
  std::unique_ptr<SweptCollisionChecker> checker_;
  std::map<std::string, int> solid_of_mesh_;  // PartGeometry::mesh_key → solid
};

// The design with part `part` translated by translation_mm in the table plane (x, y; mm).
Assembly moved(const Assembly& assembly, int part, const Eigen::Vector2d& translation_mm);

}  // namespace feasiflow::geometry
