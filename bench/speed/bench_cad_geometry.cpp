// Benchmark: geometry, graph and planner on CAD-like tessellations, where every facet of a fillet
// would otherwise be a surface of its own.
//  1. five filleted bars (40 × 40 mm section, 3 mm fillets on the four long edges, each fillet
//     tessellated into many facets; about 10,000 triangles a bar, 50,000 in all) stacked two by
//     two with a fifth across: surfaces, contacts, edges, and the time of geometry (cold: meshes
//     read and segmented), graph and plan;
//  2. one such bar of about 200,000 triangles: the time to read and segment it.
// Peak memory (VmHWM) after each figure. With OUT given, the 5-bar assembly is left in OUT/bars/
// for timing the CLI on it (graph, plan, score).
// Usage: bench_cad_geometry [OUT]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "geometry/assembly_geometry.h"
#include "geometry/write_obj.h"
#include "graph/assembly_graph.h"
#include "graph/planner/assembly_planner.h"

namespace {

using namespace feasiflow;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); }

long peak_rss_mb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6)) / 1024;
  }
  return -1;
}

// A bar along x, [0, length] × [0, width] × [0, height] (mm), its four long edges rounded with
// radius r in k facets each, its sides split into n segments along the length; caps fanned.
geometry::TriangleMesh filleted_bar(double length, double width, double height, double r, int k, int n) {
  std::vector<Eigen::Vector2d> section;  // (y, z), counter-clockwise
  const Eigen::Vector2d centres[4] = {{width - r, r}, {width - r, height - r}, {r, height - r}, {r, r}};
  for (int c = 0; c < 4; ++c) {
    for (int i = 0; i <= k; ++i) {
      const double a = (c - 1) * M_PI / 2.0 + (M_PI / 2.0) * i / k;
      section.push_back(centres[c] + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
  }
  const int p = static_cast<int>(section.size());
  geometry::TriangleMesh mesh;
  mesh.vertices_mm.resize((n + 1) * p + 2, 3);
  for (int s = 0; s <= n; ++s) {
    for (int i = 0; i < p; ++i) mesh.vertices_mm.row(s * p + i) << length * s / n, section[i].x(), section[i].y();
  }
  mesh.vertices_mm.row((n + 1) * p) << 0.0, width / 2, height / 2;
  mesh.vertices_mm.row((n + 1) * p + 1) << length, width / 2, height / 2;
  std::vector<Eigen::Vector3i> faces;
  for (int s = 0; s < n; ++s) {
    for (int i = 0; i < p; ++i) {
      const int a = s * p + i, b = s * p + (i + 1) % p, c = (s + 1) * p + (i + 1) % p, d = (s + 1) * p + i;
      faces.emplace_back(a, b, c);
      faces.emplace_back(a, c, d);
    }
  }
  for (int i = 0; i < p; ++i) {
    faces.emplace_back((n + 1) * p, (i + 1) % p, i);
    faces.emplace_back((n + 1) * p + 1, n * p + i, n * p + (i + 1) % p);
  }
  mesh.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) mesh.faces.row(static_cast<Eigen::Index>(f)) = faces[f].transpose();
  return mesh;
}

std::string pose(double angle_deg, double x, double y, double z) {
  const double a = angle_deg * M_PI / 180.0, c = std::round(std::cos(a)), s = std::round(std::sin(a));
  char text[256];
  std::snprintf(text, sizeof text, "[[%g,%g,0,%g],[%g,%g,0,%g],[0,0,1,%g],[0,0,0,1]]", c, -s, x, s, c, y, z);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? std::filesystem::path(argv[1]) : std::filesystem::temp_directory_path() / "feasiflow_bench_cad";
  const std::filesystem::path folder = out / "bars";
  std::filesystem::create_directories(folder);
  const geometry::TriangleMesh bar = filleted_bar(300, 40, 40, 3, 48, 25);
  geometry::write_obj(bar, folder / "bar.obj", "filleted bar, 300 x 40 x 40 mm, 3 mm fillets");
  // Two stacks of two bars side by side along x, a fifth across their tops (a 140 mm high CAD
  // origin below the table, as exports often have).
  const double z0 = -140;
  const std::string parts[5] = {pose(0, 0, 0, z0), pose(0, 0, 0, z0 + 40), pose(0, 0, 40, z0), pose(0, 0, 40, z0 + 40),
                                pose(90, 150, -110, z0 + 80)};
  std::string json = "{\"name\": \"bars\", \"parts\": [";
  for (int i = 0; i < 5; ++i) json += std::string(i ? "," : "") + "{\"id\": \"bar" + std::to_string(i) + "\", \"mesh\": \"bar.obj\", \"pose\": " + parts[i] + "}";
  std::ofstream(folder / "assembly.json") << json << "]}\n";

  const geometry::Assembly assembly = geometry::read_assembly(folder);
  auto start = Clock::now();
  const geometry::AssemblyGeometry g = geometry::derive_assembly_geometry(assembly);
  const double geometry_ms = ms_since(start);
  start = Clock::now();
  const graph::AssemblyGraph graph = graph::build_assembly_graph(g);
  const double graph_ms = ms_since(start);
  start = Clock::now();
  graph::AssemblyPlanner planner(graph::RobotConfig{});
  const graph::PlanResult plan = planner.plan(g);
  const double plan_ms = ms_since(start);
  std::printf("5 filleted bars, %ld triangles: %zu surfaces, %zu contacts, %zu surface edges; geometry %.0f ms, graph %.0f ms, "
              "plan %.0f ms (%s); peak memory %ld MB\n",
              static_cast<long>(5 * bar.faces.rows()), g.surfaces.size(), g.contacts.size(), graph.surface_edges.size(), geometry_ms,
              graph_ms, plan_ms, graph::to_string(plan.status).c_str(), peak_rss_mb());

  const geometry::TriangleMesh fine = filleted_bar(300, 40, 40, 3, 100, 250);
  geometry::write_obj(fine, out / "fine_bar.obj", "filleted bar, 300 x 40 x 40 mm, 3 mm fillets, fine");
  start = Clock::now();
  geometry::SegmentedMeshCache cache;
  const geometry::SegmentedMesh& segmented = cache.get(out / "fine_bar.obj", 1.0);
  std::printf("1 filleted bar, %ld triangles: %zu surfaces; read and segmented in %.0f ms; peak memory %ld MB\n",
              static_cast<long>(fine.faces.rows()), segmented.surfaces.size(), ms_since(start), peak_rss_mb());
  return 0;
}
