#include <gtest/gtest.h>

#include "geometry/assembly_checks.h"
#include "graph/assembly_graph.h"
#include "samples/dataset/dataset_reading.h"
#include "samples/dataset/perturbed_designs.h"
#include "samples/generator/part_moves.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

bool same_graph(const graph::GraceGraph& a, const graph::GraceGraph& b) {
  return a.part_ids == b.part_ids && a.surface_features == b.surface_features && a.part_features == b.part_features &&
         a.surface_edges == b.surface_edges && a.edge_features == b.edge_features;
}

// Every part, every distance, all four directions in the table plane, in that order.
TEST(PartMoves, EveryPartEveryDistanceFourDirections) {
  const auto moves = samples::single_part_moves(2, {5, 10});
  ASSERT_EQ(moves.size(), 16u);
  EXPECT_EQ(moves[0].first, 0);
  EXPECT_EQ(moves[0].second, Eigen::Vector2d(5, 0));
  EXPECT_EQ(moves[3].second, Eigen::Vector2d(0, -5));
  EXPECT_EQ(moves[4].second, Eigen::Vector2d(10, 0));
  EXPECT_EQ(moves[8].first, 1);
  EXPECT_TRUE(samples::single_part_moves(0, {5}).empty());
}

// Near-misses of the sample designs: at most the variants asked for, each a design of the same
// parts that differs from the original, that holds together and has no overlapping parts; the same
// for the same seed whatever the design's place in the list; none when none are asked for.
TEST(PerturbedDesigns, NearMissesHoldTogetherDifferAndDependOnTheSeedAndNameAlone) {
  const auto loaded = samples::load_assembly_paths({test::sample_design("five_parts_buildable"), test::sample_design("l_joint")});
  const std::vector<const geometry::Assembly*> both{&loaded[0].assembly, &loaded[1].assembly}, second{&loaded[1].assembly};
  samples::PerturbationOptions options;
  options.variants = 3;
  const auto variants = samples::perturbed_designs(both, options);
  ASSERT_GE(variants.size(), 2u);
  ASSERT_LE(variants.size(), 6u);
  for (const auto& g : variants) {
    const bool of_first = g.part_ids == loaded[0].graph.part_ids, of_second = g.part_ids == loaded[1].graph.part_ids;
    ASSERT_TRUE(of_first || of_second);
    EXPECT_FALSE(same_graph(g, of_first ? loaded[0].graph : loaded[1].graph)) << "a near-miss is another design";
  }
  const auto again = samples::perturbed_designs(both, options), alone = samples::perturbed_designs(second, options);
  ASSERT_EQ(again.size(), variants.size());
  for (std::size_t i = 0; i < variants.size(); ++i) EXPECT_TRUE(same_graph(again[i], variants[i]));
  ASSERT_FALSE(alone.empty());
  for (std::size_t i = 0; i < alone.size(); ++i) EXPECT_TRUE(same_graph(alone[i], variants[variants.size() - alone.size() + i]));
  options.seed = 2;
  const auto reseeded = samples::perturbed_designs(both, options);
  bool differs = reseeded.size() != variants.size();
  for (std::size_t i = 0; !differs && i < variants.size(); ++i) differs = !same_graph(reseeded[i], variants[i]);
  EXPECT_TRUE(differs);
  options.variants = 0;
  EXPECT_TRUE(samples::perturbed_designs(both, options).empty());
}

// What a kept near-miss is, checked on the moves themselves: the moved design of every move that
// perturbed_designs could keep passes the two geometry checks, and one that fails them is never
// among its graphs (a part of l_joint moved 20 mm into its neighbour overlaps it).
TEST(PerturbedDesigns, KeepsOnlyMovesThatPassTheGeometryChecks) {
  const auto loaded = samples::load_assembly_paths({test::sample_design("l_joint")});
  const geometry::Assembly& design = loaded[0].assembly;
  geometry::SegmentedMeshCache cache;
  geometry::InterpenetrationChecker overlaps(samples::PerturbationOptions().touch_tolerance_mm);
  std::vector<graph::GraceGraph> passing, failing;
  for (const auto& [part, translation] : samples::single_part_moves(static_cast<int>(design.parts.size()), {5, 10, 20})) {
    const auto g = geometry::derive_assembly_geometry(geometry::moved(design, part, translation), cache);
    const bool ok = geometry::contact_components(g) == 1 && !overlaps.parts_interpenetrate(g);
    (ok ? passing : failing).push_back(graph::make_grace_graph(graph::build_assembly_graph(g)));
  }
  ASSERT_FALSE(passing.empty());
  ASSERT_FALSE(failing.empty());
  samples::PerturbationOptions options;
  options.variants = 1000;  // every move that passes
  const auto kept = samples::perturbed_designs({&design}, options);
  EXPECT_EQ(kept.size(), passing.size());
  for (const auto& k : kept) {
    bool found = false;
    for (const auto& p : passing) found = found || same_graph(k, p);
    EXPECT_TRUE(found);
    for (const auto& f : failing) EXPECT_FALSE(same_graph(k, f));
  }
}

}  // namespace
}  // namespace feasiflow
