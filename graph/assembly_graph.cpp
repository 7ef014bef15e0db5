#include "graph/assembly_graph.h"

#include <algorithm>
#include <map>


namespace feasiflow::graph {

AssemblyGraph build_assembly_graph(const geometry::AssemblyGeometry& geometry) {
  AssemblyGraph graph;
  graph.name = geometry.name;
  for (const geometry::PartGeometry& p : geometry.parts) {
    PartNode node;
    node.id = p.id;
    node.type = p.type;
    node.extents_mm = p.extents_mm;
    node.volume_mm3 = p.volume_mm3;
    node.area_mm2 = p.area_mm2;
    node.position_mm = p.pose.translation();
    node.surfaces = p.surfaces;
    for (std::size_t i = 0; i < p.surfaces.size(); ++i) {
      for (std::size_t j = i + 1; j < p.surfaces.size(); ++j) {
        graph.same_part_edges.emplace_back(p.surfaces[i], p.surfaces[j]);
      }
    }
    graph.parts.push_back(std::move(node));
  }
  for (std::size_t i = 0; i < geometry.surfaces.size(); ++i) {
    const geometry::Surface& s = geometry.surfaces[i];
    SurfaceNode node;
    node.part = geometry.surface_part[i];
    node.curved = s.curved;
    node.area_mm2 = s.area_mm2;
    node.extents_mm = s.extents_mm;
    node.normal = s.normal;
    node.normal_in_part = geometry.parts[node.part].pose.linear().transpose() * s.normal;
    node.centroid_mm = s.centroid_mm;
    graph.surfaces.push_back(node);
  }

  std::map<std::pair<int, int>, SurfaceEdge> edges;
  auto edge = [&](int a, int b) -> SurfaceEdge& {
    SurfaceEdge& e = edges[{a, b}];
    e.a = a;
    e.b = b;
    e.normal_alignment = geometry.surfaces[a].normal.dot(geometry.surfaces[b].normal);
    return e;
  };
  for (const geometry::SurfaceDistance& d : geometry.distances) {
    SurfaceEdge& e = edge(d.surface_a, d.surface_b);
    e.min_distance_mm = d.min_mm;
    e.mean_distance_mm = d.mean_mm;
  }
  for (const geometry::SurfaceContact& c : geometry.contacts) {
    SurfaceEdge& e = edge(c.surface_a, c.surface_b);
    e.contact = true;
    e.contact_gap_mm = c.gap_mm;
    e.contact_area_mm2 = c.area_mm2;
  }
  for (const auto& [key, e] : edges) graph.surface_edges.push_back(e);
  return graph;
}

std::vector<std::string> part_feature_names() {
  return {"extent_0_mm", "extent_1_mm", "extent_2_mm", "volume_mm3", "area_mm2", "surface_count"};
}

std::vector<std::string> surface_feature_names() {
  return {"area_mm2", "extent_u_mm", "extent_v_mm", "normal_part_x", "normal_part_y", "normal_part_z"};
}

std::vector<std::string> surface_edge_feature_names() {
  return {"min_distance_mm", "mean_distance_mm", "contact", "contact_area_mm2", "normal_alignment"};
}

Eigen::MatrixXd part_features(const AssemblyGraph& graph) {
  Eigen::MatrixXd f(static_cast<Eigen::Index>(graph.parts.size()), 6);
  for (std::size_t i = 0; i < graph.parts.size(); ++i) {
    const PartNode& p = graph.parts[i];
    const auto r = static_cast<Eigen::Index>(i);
    f.row(r).head<3>() = p.extents_mm.transpose();
    f(r, 3) = p.volume_mm3;
    f(r, 4) = p.area_mm2;
    f(r, 5) = static_cast<double>(p.surfaces.size());
  }
  return f;
}

Eigen::MatrixXd surface_features(const AssemblyGraph& graph) {
  Eigen::MatrixXd f(static_cast<Eigen::Index>(graph.surfaces.size()), 6);
  for (std::size_t i = 0; i < graph.surfaces.size(); ++i) {
    const SurfaceNode& s = graph.surfaces[i];
    f.row(static_cast<Eigen::Index>(i)) << s.area_mm2, s.extents_mm.x(), s.extents_mm.y(),
        s.normal_in_part.x(), s.normal_in_part.y(), s.normal_in_part.z();
  }
  return f;
}

Eigen::MatrixXd surface_edge_features(const AssemblyGraph& graph) {
  Eigen::MatrixXd f(static_cast<Eigen::Index>(graph.surface_edges.size()), 5);
  for (std::size_t i = 0; i < graph.surface_edges.size(); ++i) {
    const SurfaceEdge& e = graph.surface_edges[i];
    f.row(static_cast<Eigen::Index>(i)) << e.min_distance_mm, e.mean_distance_mm, e.contact ? 1.0 : 0.0,
        e.contact_area_mm2, e.normal_alignment;
  }
  return f;
}

}  // namespace feasiflow::graph
