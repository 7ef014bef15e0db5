// Benchmark: the planner and the generator.
//  1. planner time per design (geometry derived beforehand), median over 200 generated designs of
//     5, 6 and 7 parts, and the time for geometry (contacts only) plus planning;
//  2. generating a labelled data set of the paper's size (6036 five-part, 2865 six-part designs)
//     with all cores, in designs per second;
//  3. its difficulty: the feasible fraction per part count, and the AUROC with which each simple
//     statistic alone separates feasible from infeasible designs (max(A, 1 − A): either direction).
// Usage: bench_dataset [COUNT5 COUNT6]   (defaults: the paper's 6036 2865)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "analysis/metrics/roc.h"
#include "common/part_types.h"
#include "geometry/assembly_geometry.h"
#include "graph/planner/assembly_planner.h"
#include "samples/catalog/part_catalog.h"
#include "samples/dataset/dataset_generation.h"
#include "samples/generator/assembly_generator.h"

namespace {

using namespace feasiflow;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int count5 = argc > 2 ? std::stoi(argv[1]) : 6036, count6 = argc > 2 ? std::stoi(argv[2]) : 2865;
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / "feasiflow-bench-dataset";
  std::filesystem::remove_all(folder);
  samples::write_part_catalog(folder / "parts");

  for (int n_parts : {5, 6, 7}) {
    geometry::SegmentedMeshCache cache(geometry::contacts_only());
    graph::AssemblyPlanner planner(graph::RobotConfig{});
    std::vector<double> plan_ms, total_ms;
    for (int i = 0; i < 200; ++i) {
      geometry::Assembly a = samples::generate_assembly(n_parts, 1000 + static_cast<std::uint64_t>(i), "b", "../parts");
      for (auto& p : a.parts) p.mesh_file = folder / "parts" / samples::catalog_mesh_file_name(p.type);
      const auto start = Clock::now();
      const auto g = geometry::derive_assembly_geometry(a, cache);
      const auto planning = Clock::now();
      planner.plan(g);
      plan_ms.push_back(ms_since(planning));
      total_ms.push_back(ms_since(start));
    }
    std::printf("planner, %d parts: %.2f ms median (geometry + plan %.2f ms), over 200 designs\n", n_parts,
                median(plan_ms), median(total_ms));
  }

  samples::DatasetOptions options;
  options.part_counts = {5, 6};
  options.counts = {count5, count6};
  options.seed = 1;
  const auto summary = samples::generate_dataset(options, folder / "data");
  std::printf("data set of %d + %d designs: %.1f s with %u threads, %.0f designs/s\n", count5, count6,
              summary.seconds, std::thread::hardware_concurrency(), (count5 + count6) / summary.seconds);

  // Difficulty: simple statistics of each design against its label.
  std::map<int, std::map<std::string, std::vector<double>>> statistic;
  std::map<int, std::vector<bool>> feasible;
  std::ifstream manifest(folder / "data/manifest.csv");
  std::string line;
  std::getline(manifest, line);
  geometry::SegmentedMeshCache cache(geometry::contacts_only());
  while (std::getline(manifest, line)) {
    const std::string id = line.substr(0, line.find(','));
    const geometry::Assembly a = geometry::read_assembly(folder / "data" / id);
    if (!a.label) continue;
    const auto g = geometry::derive_assembly_geometry(a, cache);
    const int n = static_cast<int>(a.parts.size());
    auto& s = statistic[n];
    for (const common::PartType& type : common::builtin_part_catalog().types) {
      s["count of " + type.name].push_back(static_cast<double>(std::count_if(a.parts.begin(), a.parts.end(), [&](const auto& p) { return p.type == type.name; })));
    }
    Eigen::AlignedBox3d box;
    for (const auto& p : g.parts) {
      box.extend(p.world_mesh.vertices_mm.colwise().minCoeff().transpose());
      box.extend(p.world_mesh.vertices_mm.colwise().maxCoeff().transpose());
    }
    s["bounding-box area"].push_back(box.sizes().x() * box.sizes().y());
    s["number of contacts"].push_back(static_cast<double>(g.contacts.size()));
    s["number of surfaces"].push_back(static_cast<double>(g.surfaces.size()));
    feasible[n].push_back(a.label->feasible);
  }
  for (const auto& row : summary.per_part_count) {
    std::printf("%d parts: %d designs, %.1f%% feasible before balancing\n", row.n_parts, row.designs,
                100.0 * row.feasible / row.designs);
    for (const auto& [name, values] : statistic[row.n_parts]) {
      const double a = analysis::auroc(values, feasible[row.n_parts]);
      std::printf("  AUROC of %-24s %.3f\n", (name + ":").c_str(), std::max(a, 1.0 - a));
    }
  }
  std::filesystem::remove_all(folder);
  return 0;
}
