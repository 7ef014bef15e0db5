// Text forms of an AssemblyGraph: JSON (for tools) and Graphviz DOT (for eyes).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "graph/assembly_graph.h"

namespace feasiflow::graph {

// Surface node name used in both forms: "<part id>/s<k>", k its index within the part.
std::string surface_name(const AssemblyGraph& graph, int surface);

// {"name", "parts": [...], "surfaces": [{"id", "part", "area_mm2", "normal", …}],
//  "contacts": [{"a", "b", "gap_mm", "area_mm2"}],
//  "edges": [{"kind": "surface_surface"|"same_part"|"surface_part", "a", "b", …}]}
nlohmann::json graph_to_json(const AssemblyGraph& graph);

// Parts as boxes, surfaces as ellipses clustered by part, contacts as bold edges.
std::string graph_to_dot(const AssemblyGraph& graph);

}  // namespace feasiflow::graph
