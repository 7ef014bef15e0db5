// Benchmark: time to derive surfaces, contacts and the graph.
//  1. a 6-part catalog assembly (the sample frame without its two upper brackets), median of 50:
//     cold (meshes read and segmented every time) and warm (a SegmentedMeshCache, as batch work
//     over a data set has), with the warm time split into contacts, distances and the rest;
//  2. an assembly of two touching boxes whose meshes have ~100k triangles each, median of 5.
// Usage: bench_geometry   (run from anywhere; prints one line per figure)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <vector>

#include "geometry/assembly_geometry.h"
#include "geometry/write_obj.h"
#include "graph/assembly_graph.h"
#include "samples/catalog/part_catalog.h"

namespace {

using namespace feasiflow;

double median_ms(int runs, const std::function<void()>& work) {
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) {
    const auto start = std::chrono::steady_clock::now();
    work();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

// A box [0, size]³ whose faces are each split into n×n squares of two triangles.
geometry::TriangleMesh subdivided_box(double size, int n) {
  geometry::TriangleMesh mesh;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> faces;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const int base = static_cast<int>(vertices.size());
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; j <= n; ++j) {
          Eigen::Vector3d p;
          p[axis] = side * size;
          p[u] = size * i / n;
          p[v] = size * j / n;
          vertices.push_back(p);
        }
      }
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          const int a = base + i * (n + 1) + j, b = a + (n + 1), c = b + 1, d = a + 1;
          // (u, v, axis) is right-handed: counter-clockwise in (u, v) faces +axis.
          if (side == 1) {
            faces.emplace_back(a, b, c);
            faces.emplace_back(a, c, d);
          } else {
            faces.emplace_back(a, c, b);
            faces.emplace_back(a, d, c);
          }
        }
      }
    }
  }
  mesh.vertices_mm.resize(static_cast<Eigen::Index>(vertices.size()), 3);
  for (std::size_t i = 0; i < vertices.size(); ++i) mesh.vertices_mm.row(static_cast<Eigen::Index>(i)) = vertices[i].transpose();
  mesh.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t i = 0; i < faces.size(); ++i) mesh.faces.row(static_cast<Eigen::Index>(i)) = faces[i].transpose();
  return mesh;
}

}  // namespace

int main() {
  const std::filesystem::path source(FEASIFLOW_SOURCE_DIR);
  geometry::Assembly six = geometry::read_assembly(source / "samples/data/assemblies/frame");
  six.parts.resize(6);  // p0–p3 and the two lower brackets
  std::size_t surfaces = 0, edges = 0;
  const double cold_ms = median_ms(50, [&] {
    const auto g = graph::build_assembly_graph(geometry::derive_assembly_geometry(six));
    surfaces = g.surfaces.size();
    edges = g.surface_edges.size();
  });
  geometry::SegmentedMeshCache cache;
  const double warm_ms = median_ms(50, [&] {
    graph::build_assembly_graph(geometry::derive_assembly_geometry(six, cache));
  });
  const geometry::AssemblyGeometry derived = geometry::derive_assembly_geometry(six, cache);
  const double contacts_ms = median_ms(50, [&] {
    geometry::find_surface_contacts(derived.surfaces, derived.surface_part);
  });
  const double distances_ms = median_ms(50, [&] {
    geometry::surface_distances(derived.surfaces, derived.surface_part);
  });
  std::printf("6-part catalog assembly (%zu surfaces, %zu surface-surface edges), median over 50:\n"
              "  cold (read + segment meshes, contacts, distances, graph): %.2f ms\n"
              "  warm (meshes cached): %.2f ms, of which contacts %.2f ms, distances %.2f ms\n",
              surfaces, edges, cold_ms, warm_ms, contacts_ms, distances_ms);

  const std::filesystem::path folder = std::filesystem::temp_directory_path() / "feasiflow-bench-geometry";
  std::filesystem::create_directories(folder);
  const geometry::TriangleMesh box = subdivided_box(100.0, 90);
  geometry::write_obj(box, folder / "box.obj", "bench box");
  geometry::Assembly big;
  big.name = "big";
  for (int i = 0; i < 2; ++i) {
    geometry::AssemblyPart part;
    part.id = "box" + std::to_string(i);
    part.mesh_file = folder / "box.obj";
    part.mesh_ref = "box.obj";
    part.pose = Eigen::Translation3d(100.0 * i, 0, 0) * Eigen::Isometry3d::Identity();
    big.parts.push_back(part);
  }
  std::size_t contacts = 0;
  const double big_ms = median_ms(5, [&] {
    const auto g = graph::build_assembly_graph(geometry::derive_assembly_geometry(big));
    contacts = 0;
    for (const auto& e : g.surface_edges) contacts += e.contact ? 1 : 0;
  });
  std::printf("2 touching boxes of %ld triangles each: %.0f ms median over 5 (%zu contact)\n",
              static_cast<long>(box.faces.rows()), big_ms, contacts);
  std::filesystem::remove_all(folder);
  return 0;
}
