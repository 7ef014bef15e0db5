#include "samples/dataset/perturbed_designs.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <random>

#include "common/fnv1a.h"
#include "geometry/assembly_checks.h"
#include "graph/assembly_graph.h"
#include "samples/generator/part_moves.h"

namespace feasiflow::samples {

namespace {

// A name's share of its seed, the same on every machine: FNV-1a's steps from the basis the seeds
// were first made with.
std::uint64_t name_hash(const std::string& name) { return common::fnv1a(name, common::kFnv1aTruncatedOffsetBasis); }

}  // namespace

std::vector<graph::GraceGraph> perturbed_designs(const std::vector<const geometry::Assembly*>& designs, const PerturbationOptions& options) {
  std::vector<std::vector<graph::GraceGraph>> per_design(designs.size());
  tbb::enumerable_thread_specific<geometry::SegmentedMeshCache> caches([&] { return geometry::SegmentedMeshCache(options.geometry); });
  tbb::enumerable_thread_specific<geometry::InterpenetrationChecker> overlaps(options.touch_tolerance_mm);
  tbb::parallel_for(std::size_t{0}, designs.size(), [&](std::size_t i) {
    const geometry::Assembly& design = *designs[i];
    auto moves = single_part_moves(static_cast<int>(design.parts.size()), options.moves_mm);
    std::mt19937_64 rng(options.seed ^ name_hash(design.name));
    std::shuffle(moves.begin(), moves.end(), rng);
    for (const auto& [part, translation] : moves) {
      if (static_cast<int>(per_design[i].size()) >= options.variants) break;
      const geometry::AssemblyGeometry g = geometry::derive_assembly_geometry(geometry::moved(design, part, translation), caches.local());
      if (geometry::contact_components(g) != 1 || overlaps.local().parts_interpenetrate(g)) continue;
      per_design[i].push_back(graph::make_grace_graph(graph::build_assembly_graph(g)));
    }
  });
  std::vector<graph::GraceGraph> out;
  for (auto& graphs : per_design) {
    for (auto& g : graphs) out.push_back(std::move(g));
  }
  return out;
}

}  // namespace feasiflow::samples
