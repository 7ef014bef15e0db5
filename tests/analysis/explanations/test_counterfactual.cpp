// Counterfactuals on the shipped sample designs with the shipped small model.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/explanations/counterfactual.h"
#include "analysis/explanations/diagnosis.h"
#include "analysis/explanations/gradient_map.h"
#include "analysis/model/feasibility_model.h"
#include "geometry/assembly_checks.h"
#include "graph/grace_features.h"
#include "graph/planner/assembly_planner.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

const analysis::FeasibilityModel& model() {
  static const analysis::FeasibilityModel m = analysis::FeasibilityModel::load(test::source_path("samples/data/model"));
  return m;
}

double log_q(const geometry::Assembly& a, geometry::SegmentedMeshCache& cache) {
  return model().score({graph::grace_graph_of_assembly(a, cache)}, {a.name})[0].log_q;
}

TEST(Counterfactual, MovesStayWithinBudgetAndTheVerdictIsThePlanners) {
  geometry::SegmentedMeshCache cache;
  for (const char* name : {"floating_part", "frame"}) {
    const geometry::Assembly design = test::sample_assembly(name);
    analysis::CounterfactualOptions options;
    options.max_moves = 3;
    options.max_total_mm = 60;
    for (const bool random : {false, true}) {
      SCOPED_TRACE(std::string(name) + (random ? " random" : " gradient"));
      const analysis::Counterfactual c = random ? analysis::random_counterfactual(model(), design, cache, options)
                                                : analysis::search_counterfactual(model(), design, cache, options);
      EXPECT_LE(c.total_mm, options.max_total_mm + 1e-9);
      EXPECT_LE(c.moves.size(), 3u);
      const geometry::AssemblyGeometry changed = geometry::derive_assembly_geometry(c.design, cache);
      EXPECT_FALSE(geometry::parts_interpenetrate(changed, options.robot.touch_tolerance_mm));
      EXPECT_LE(geometry::contact_components(changed),
                geometry::contact_components(geometry::derive_assembly_geometry(design, cache)));
      EXPECT_NEAR(c.score_after, log_q(c.design, cache), 1e-9);
      // Both ask the planner about the design as given, then within the same budget of runs.
      EXPECT_GE(c.planner_runs, 1);
      EXPECT_LE(c.planner_runs, options.max_planner_runs);
      // The frame is buildable as given: no move. The floating part stays unbuildable within three
      // moves of 60 mm in all under the shipped model, and the search returns the best it saw.
      const bool buildable = std::string(name) == "frame";
      EXPECT_EQ(c.verified, buildable);
      EXPECT_EQ(c.moves.empty(), buildable);
      if (!random) {
        EXPECT_GE(c.score_after, c.score_before);
      }
      // The verdict is the planner's on the changed design.
      ASSERT_TRUE(c.planner_status.has_value());
      graph::AssemblyPlanner planner(options.robot);
      EXPECT_EQ(planner.plan(changed).status, *c.planner_status);
      EXPECT_EQ(c.verified, *c.planner_status == graph::PlanStatus::feasible);
    }
  }
}

// The planner judges the design as given before any move: a buildable design needs none, and a
// budget of one planner run leaves an unbuildable design unchanged.
TEST(Counterfactual, TheDesignAsGivenIsJudgedFirst) {
  geometry::SegmentedMeshCache cache;
  analysis::CounterfactualOptions options;
  for (const bool random : {false, true}) {
    SCOPED_TRACE(random ? "random" : "gradient");
    const auto search = [&](const geometry::Assembly& design) {
      return random ? analysis::random_counterfactual(model(), design, cache, options)
                    : analysis::search_counterfactual(model(), design, cache, options);
    };
    options.max_planner_runs = 7;
    const analysis::Counterfactual frame = search(test::sample_assembly("frame"));
    EXPECT_TRUE(frame.verified);
    EXPECT_TRUE(frame.moves.empty());
    EXPECT_EQ(frame.planner_runs, 1);
    options.max_planner_runs = 1;
    const analysis::Counterfactual floating = search(test::sample_assembly("floating_part"));
    EXPECT_FALSE(floating.verified);
    EXPECT_EQ(floating.planner_status, graph::PlanStatus::infeasible);
    EXPECT_TRUE(floating.moves.empty());
    EXPECT_EQ(floating.planner_runs, 1);
    EXPECT_DOUBLE_EQ(floating.score_after, floating.score_before);
  }
}

// The walk does not depend on the planner, and the planner judges its designs in a fixed order
// (the search's from the highest log q down, the random baseline's from the farthest moved back),
// stopping at the first it accepts: a smaller budget of runs sees a prefix of the same verdicts.
TEST(Counterfactual, ASmallerPlannerBudgetJudgesAPrefixOfTheSameDesigns) {
  geometry::SegmentedMeshCache cache;
  const geometry::Assembly design = test::sample_assembly("floating_part");
  for (const bool random : {false, true}) {
    SCOPED_TRACE(random ? "random" : "gradient");
    analysis::CounterfactualOptions options;
    const auto search = [&](int runs) {
      options.max_planner_runs = runs;
      return random ? analysis::random_counterfactual(model(), design, cache, options)
                    : analysis::search_counterfactual(model(), design, cache, options);
    };
    const analysis::Counterfactual two = search(2), seven = search(7);
    EXPECT_EQ(two.designs_scored, seven.designs_scored);
    EXPECT_EQ(two.planner_runs, 2);
    // Under the shipped model neither walk reaches a buildable design of this one (the first test).
    EXPECT_FALSE(two.verified);
    EXPECT_FALSE(seven.verified);
    if (!random) {
      // Two runs judge the walk's design of highest log q, and more runs go on to lower ones.
      EXPECT_GT(two.score_after, two.score_before);
      EXPECT_EQ(two.planner_status, graph::PlanStatus::infeasible);
      EXPECT_LE(seven.score_after, two.score_after + 1e-9);
    } else {
      // Two runs judge the random walk's last design, which is then the result.
      EXPECT_EQ(two.planner_status, graph::PlanStatus::infeasible);
      EXPECT_GE(two.moves.size(), seven.moves.size());
    }
  }
}

// The L-joint with one profile pulled 40 mm away is not buildable; its verified counterfactual
// keeps only moves the planner needs: without any one of them it rejects the design.
TEST(Counterfactual, AVerifiedCounterfactualKeepsOnlyTheMovesThePlannerNeeds) {
  geometry::SegmentedMeshCache cache;
  const geometry::Assembly pulled = geometry::moved(test::sample_assembly("l_joint"), 0, {0, -40});
  graph::AssemblyPlanner planner{graph::RobotConfig{}};
  const auto buildable = [&](const geometry::Assembly& design) {
    return planner.plan(geometry::derive_assembly_geometry(design, cache)).status == graph::PlanStatus::feasible;
  };
  ASSERT_FALSE(buildable(pulled));
  analysis::CounterfactualOptions options;
  options.drop_unneeded_moves = false;
  const analysis::Counterfactual all = analysis::search_counterfactual(model(), pulled, cache, options);
  options.drop_unneeded_moves = true;
  const analysis::Counterfactual kept = analysis::search_counterfactual(model(), pulled, cache, options);
  ASSERT_TRUE(all.verified);
  ASSERT_TRUE(kept.verified);
  EXPECT_EQ(all.planner_runs_dropping, 0);
  EXPECT_GT(kept.planner_runs_dropping, 0);
  EXPECT_LE(kept.total_mm, all.total_mm + 1e-9);
  EXPECT_LE(kept.moves.size(), all.moves.size());
  EXPECT_TRUE(buildable(kept.design));
  EXPECT_NEAR(kept.score_after, log_q(kept.design, cache), 1e-9);
  const auto part_index = [&](const std::string& id) {
    for (std::size_t i = 0; i < pulled.parts.size(); ++i) {
      if (pulled.parts[i].id == id) return static_cast<int>(i);
    }
    return -1;
  };
  for (std::size_t m = 0; m < kept.moves.size(); ++m) {
    SCOPED_TRACE("without move " + std::to_string(m));
    geometry::Assembly design = pulled;
    for (std::size_t k = 0; k < kept.moves.size(); ++k) {
      if (k != m) design = geometry::moved(design, part_index(kept.moves[k].part), kept.moves[k].translation_mm);
    }
    EXPECT_FALSE(buildable(design));
  }
}

}  // namespace
}  // namespace feasiflow
