#include "graph/graph_output.h"

#include <algorithm>
#include <sstream>

namespace feasiflow::graph {

namespace {

nlohmann::json vec(const Eigen::VectorXd& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

}  // namespace

std::string surface_name(const AssemblyGraph& graph, int surface) {
  const PartNode& part = graph.parts[graph.surfaces[surface].part];
  const auto k = std::find(part.surfaces.begin(), part.surfaces.end(), surface) - part.surfaces.begin();
  return part.id + "/s" + std::to_string(k);
}

nlohmann::json graph_to_json(const AssemblyGraph& graph) {
  nlohmann::json doc;
  doc["name"] = graph.name;
  doc["parts"] = nlohmann::json::array();
  for (const PartNode& p : graph.parts) {
    nlohmann::json surfaces = nlohmann::json::array();
    for (int s : p.surfaces) surfaces.push_back(surface_name(graph, s));
    doc["parts"].push_back({{"id", p.id},
                            {"type", p.type.empty() ? nlohmann::json() : nlohmann::json(p.type)},
                            {"position_mm", vec(p.position_mm)},
                            {"extents_mm", vec(p.extents_mm)},
                            {"volume_mm3", p.volume_mm3},
                            {"area_mm2", p.area_mm2},
                            {"surfaces", surfaces}});
  }
  doc["surfaces"] = nlohmann::json::array();
  for (std::size_t i = 0; i < graph.surfaces.size(); ++i) {
    const SurfaceNode& s = graph.surfaces[i];
    doc["surfaces"].push_back({{"id", surface_name(graph, static_cast<int>(i))},
                               {"part", graph.parts[s.part].id},
                               {"kind", s.curved ? "curved" : "planar"},
                               {"area_mm2", s.area_mm2},
                               {"extents_mm", vec(s.extents_mm)},
                               {"normal", vec(s.normal)},
                               {"normal_in_part", vec(s.normal_in_part)},
                               {"centroid_mm", vec(s.centroid_mm)}});
  }
  doc["contacts"] = nlohmann::json::array();
  doc["edges"] = nlohmann::json::array();
  for (const SurfaceEdge& e : graph.surface_edges) {
    const std::string a = surface_name(graph, e.a), b = surface_name(graph, e.b);
    if (e.contact) {
      doc["contacts"].push_back({{"a", a}, {"b", b}, {"gap_mm", e.contact_gap_mm}, {"area_mm2", e.contact_area_mm2}});
    }
    doc["edges"].push_back({{"kind", "surface_surface"},
                            {"a", a},
                            {"b", b},
                            {"min_distance_mm", e.min_distance_mm},
                            {"mean_distance_mm", e.mean_distance_mm},
                            {"contact", e.contact},
                            {"contact_area_mm2", e.contact_area_mm2},
                            {"normal_alignment", e.normal_alignment}});
  }
  for (const auto& [a, b] : graph.same_part_edges) {
    doc["edges"].push_back({{"kind", "same_part"}, {"a", surface_name(graph, a)}, {"b", surface_name(graph, b)}});
  }
  for (std::size_t i = 0; i < graph.surfaces.size(); ++i) {
    doc["edges"].push_back({{"kind", "surface_part"},
                            {"a", surface_name(graph, static_cast<int>(i))},
                            {"b", graph.parts[graph.surfaces[i].part].id}});
  }
  return doc;
}

std::string graph_to_dot(const AssemblyGraph& graph) {
  std::ostringstream out;
  out << "graph \"" << graph.name << "\" {\n  node [fontname=\"DejaVu Sans\"];\n";
  for (std::size_t p = 0; p < graph.parts.size(); ++p) {
    const PartNode& part = graph.parts[p];
    out << "  subgraph \"cluster_" << part.id << "\" {\n    label=\"" << part.id
        << (part.type.empty() ? "" : " (" + part.type + ")") << "\";\n";
    out << "    \"" << part.id << "\" [shape=box];\n";
    for (std::size_t k = 0; k < part.surfaces.size(); ++k) {
      const int s = part.surfaces[k];
      out << "    \"" << surface_name(graph, s) << "\" [shape=ellipse, label=\"s" << k << "\\n"
          << static_cast<long>(graph.surfaces[s].area_mm2 + 0.5) << " mm²\"];\n";
      out << "    \"" << surface_name(graph, s) << "\" -- \"" << part.id << "\" [style=dotted];\n";
    }
    out << "  }\n";
  }
  for (const SurfaceEdge& e : graph.surface_edges) {
    out << "  \"" << surface_name(graph, e.a) << "\" -- \"" << surface_name(graph, e.b) << "\"";
    if (e.contact) {
      out << " [style=bold, color=\"#d55e00\", label=\"" << static_cast<long>(e.contact_area_mm2 + 0.5) << " mm²\"]";
    } else {
      out << " [color=\"#999999\", label=\"" << static_cast<long>(e.min_distance_mm + 0.5) << " mm\"]";
    }
    out << ";\n";
  }
  out << "}\n";
  return out.str();
}

}  // namespace feasiflow::graph
