#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <iostream>
#include <memory>

#include "apps/commands.h"
#include "apps/geometry_options.h"
#include "common/output_schema.h"
#include "geometry/assembly_geometry.h"
#include "graph/assembly_graph.h"
#include "graph/graph_output.h"

namespace feasiflow::apps {

namespace {

struct GraphOptions {
  std::string assembly;
  std::string format = "json";
  geometry::GeometryOptions geometry;
};

std::string graph_as_text(const graph::AssemblyGraph& g) {
  std::string out;
  std::size_t contacts = 0;
  for (const auto& e : g.surface_edges) contacts += e.contact ? 1 : 0;
  out += fmt::format("{}: {} parts, {} surfaces, {} contacts, {} surface-surface edges\n", g.name,
                     g.parts.size(), g.surfaces.size(), contacts, g.surface_edges.size());
  for (const auto& p : g.parts) {
    out += fmt::format("  part {:<8} {:<14} {:>2} surfaces  at ({:.1f}, {:.1f}, {:.1f}) mm\n", p.id,
                       p.type.empty() ? "-" : p.type, p.surfaces.size(), p.position_mm.x(),
                       p.position_mm.y(), p.position_mm.z());
  }
  for (const auto& e : g.surface_edges) {
    if (!e.contact) continue;
    out += fmt::format("  contact {:<10} -- {:<10} gap {:5.2f} mm  area {:8.1f} mm²\n",
                       graph::surface_name(g, e.a), graph::surface_name(g, e.b), e.contact_gap_mm,
                       e.contact_area_mm2);
  }
  return out;
}

}  // namespace

Command add_graph_command(CLI::App& app) {
  auto o = std::make_shared<GraphOptions>();
  CLI::App* sub = app.add_subcommand(
      "graph", "Derive an assembly's surfaces (planar faces, curved patches), contacts and surface distances from its meshes "
               "and poses, and print its assembly graph.");
  sub->add_option("assembly", o->assembly, "assembly folder or its assembly.json")->required();
  sub->add_option("--format", o->format, "json (parts, surfaces, contacts, edges), dot (Graphviz) or text")
      ->check(CLI::IsMember({"json", "dot", "text"}))
      ->capture_default_str();
  add_geometry_options(sub, o->geometry, true);
  return {sub, [o] {
            const geometry::Assembly assembly = geometry::read_assembly(o->assembly);
            const geometry::AssemblyGeometry geometry = geometry::derive_assembly_geometry(assembly, o->geometry);
            log_geometry_warnings(geometry);
            const graph::AssemblyGraph g = graph::build_assembly_graph(geometry);
            spdlog::debug("{}: {} parts, {} surfaces, {} surface edges", g.name, g.parts.size(),
                          g.surfaces.size(), g.surface_edges.size());
            if (o->format == "json") std::cout << common::with_schema("graph", graph::graph_to_json(g)).dump(2) << "\n";
            else if (o->format == "dot") std::cout << graph::graph_to_dot(g);
            else std::cout << graph_as_text(g);
            return 0;
          }};
}

}  // namespace feasiflow::apps
