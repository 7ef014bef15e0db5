#include "samples/dataset/design_statistics.h"

#include <algorithm>
#include <cmath>

#include "common/part_types.h"

namespace feasiflow::samples {

std::vector<std::string> design_statistic_names(const common::PartCatalog& catalog) {
  std::vector<std::string> n{"parts"};
  for (const common::PartType& t : catalog.types) n.push_back("count_" + t.name);
  for (const char* s : {"contacts", "contact_area_mm2", "largest_contact_mm2", "surfaces", "extent_long_mm", "extent_short_mm",
                        "height_mm", "footprint_area_mm2", "layers", "blocked_approaches", "blocked_grasps",
                        "parts_that_cannot_go_last"}) {
    n.push_back(s);
  }
  return n;
}

std::vector<bool> design_statistic_is_count(const common::PartCatalog& catalog) {
  std::vector<bool> out;
  for (const std::string& name : design_statistic_names(catalog)) out.push_back(name.find("_mm") == std::string::npos);
  return out;
}

Eigen::RowVectorXd design_statistics(const geometry::AssemblyGeometry& g, const graph::BlockingCounts& b, double touch_tolerance_mm,
                                     const common::PartCatalog& catalog) {
  std::vector<double> s{static_cast<double>(g.parts.size())};
  for (const common::PartType& t : catalog.types) {
    s.push_back(static_cast<double>(std::count_if(g.parts.begin(), g.parts.end(), [&](const auto& p) { return p.type == t.name; })));
  }
  double total = 0.0, largest = 0.0;
  for (const auto& c : g.contacts) {
    total += c.area_mm2;
    largest = std::max(largest, c.area_mm2);
  }
  Eigen::AlignedBox3d box;
  int layers = 0;
  for (const auto& p : g.parts) {
    const Eigen::Vector3d lo = p.world_mesh.vertices_mm.colwise().minCoeff().transpose();
    box.extend(lo);
    box.extend(Eigen::Vector3d(p.world_mesh.vertices_mm.colwise().maxCoeff().transpose()));
    layers += std::abs(lo.z()) > touch_tolerance_mm ? 1 : 0;  // as the planner's table support
  }
  const Eigen::Vector3d size = box.sizes();
  auto fraction = [](int part, int whole) { return whole > 0 ? static_cast<double>(part) / whole : 0.0; };
  for (double v : {static_cast<double>(g.contacts.size()), total, largest, static_cast<double>(g.surfaces.size()),
                   std::max(size.x(), size.y()), std::min(size.x(), size.y()), size.z(), size.x() * size.y(),
                   static_cast<double>(layers), fraction(b.blocked_approaches, b.approaches), fraction(b.blocked_grasps, b.grasps),
                   fraction(b.parts_that_cannot_go_last, static_cast<int>(g.parts.size()))}) {
    s.push_back(v);
  }
  return Eigen::Map<const Eigen::RowVectorXd>(s.data(), static_cast<Eigen::Index>(s.size()));
}

Eigen::MatrixXd design_statistics(const std::vector<const geometry::Assembly*>& designs, const graph::RobotConfig& robot,
                                  const common::PartCatalog& catalog, const std::function<void(std::size_t, std::size_t)>& progress) {
  Eigen::MatrixXd x(static_cast<Eigen::Index>(designs.size()), static_cast<Eigen::Index>(design_statistic_names(catalog).size()));
  geometry::SegmentedMeshCache cache(geometry::contacts_only());
  graph::AssemblyPlanner planner(robot);
  for (std::size_t i = 0; i < designs.size(); ++i) {
    const geometry::AssemblyGeometry g = geometry::derive_assembly_geometry(*designs[i], cache);
    x.row(static_cast<Eigen::Index>(i)) = design_statistics(g, planner.blocking_counts(g), robot.touch_tolerance_mm, catalog);
    if (progress) progress(i + 1, designs.size());
  }
  return x;
}

}  // namespace feasiflow::samples
