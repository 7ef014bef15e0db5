#include "geometry/assembly_checks.h"

#include <functional>
#include <numeric>
#include <vector>


namespace feasiflow::geometry {

int contact_components(const AssemblyGeometry& geometry) {
  std::vector<int> parent(geometry.parts.size());
  std::iota(parent.begin(), parent.end(), 0);
  const std::function<int(int)> root = [&](int i) { return parent[i] == i ? i : parent[i] = root(parent[i]); };
  for (const auto& contact : geometry.contacts) {
    parent[root(geometry.surface_part[contact.surface_a])] = root(geometry.surface_part[contact.surface_b]);
  }
  int components = 0;
  for (std::size_t i = 0; i < parent.size(); ++i) components += root(static_cast<int>(i)) == static_cast<int>(i);
  return components;
}

bool parts_interpenetrate(const AssemblyGeometry& geometry, double tolerance_mm) {
  return InterpenetrationChecker(tolerance_mm).parts_interpenetrate(geometry);
}

InterpenetrationChecker::InterpenetrationChecker(double tolerance_mm) : checker_(std::make_unique<SweptCollisionChecker>(tolerance_mm)) {}
InterpenetrationChecker::~InterpenetrationChecker() = default;

bool InterpenetrationChecker::parts_interpenetrate(const AssemblyGeometry& geometry) {
  std::vector<int> solids;
  for (const auto& p : geometry.parts) {
    auto it = solid_of_mesh_.find(p.mesh_key);
    if (it == solid_of_mesh_.end()) it = solid_of_mesh_.emplace(p.mesh_key, checker_->add_solid(transformed(p.world_mesh, p.pose.inverse()))).first;
    solids.push_back(it->second);
  }
  const Eigen::Vector3d still = Eigen::Vector3d::Zero();
  for (std::size_t a = 0; a < solids.size(); ++a) {
    for (std::size_t b = a + 1; b < solids.size(); ++b) {
      const auto& pa = geometry.parts[a].pose;
      const auto& pb = geometry.parts[b].pose;
      if (!checker_->swept_bounds(solids[a], pa, still).intersects(checker_->swept_bounds(solids[b], pb, still))) continue;
      if (checker_->sweep_hits(solids[a], pa, still, solids[b], pb)) return true;
    }
  }
  return false;
}

Assembly moved(const Assembly& assembly, int part, const Eigen::Vector2d& translation_mm) {
  Assembly out = assembly;
  out.parts[static_cast<std::size_t>(part)].pose.translation().head<2>() += translation_mm;
  return out;
}

}  // namespace feasiflow::geometry
