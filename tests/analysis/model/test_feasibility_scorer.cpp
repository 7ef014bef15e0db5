// The scorer interface on both scorers: an ensemble of two copies of the shipped model is that
// model standardised, in its scores, its feature gradients (checked against central differences of
// its own score) and its gradient map; load_feasibility_scorer reads either folder.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/explanations/gradient_map.h"
#include "analysis/model/ensemble_model.h"
#include "analysis/model/feasibility_model.h"
#include "analysis/model/feasibility_scorer.h"
#include "graph/grace_features.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

// Two members, each the shipped model (models are not copied: each is loaded).
std::vector<analysis::FeasibilityModel> shipped_twice() {
  std::vector<analysis::FeasibilityModel> members;
  for (int k = 0; k < 2; ++k) members.push_back(analysis::FeasibilityModel::load(test::shipped_model()));
  return members;
}

struct Designs {
  std::vector<graph::GraceGraph> graphs;
  std::vector<std::string> ids;
  std::vector<bool> feasible;
};

// The shipped designs of the model's part counts, labelled as the planner labels them.
Designs five_and_six_part_samples(geometry::SegmentedMeshCache& cache) {
  Designs d;
  for (const auto& [name, feasible] : std::vector<std::pair<std::string, bool>>{
           {"five_parts_blocked", false}, {"five_parts_buildable", true}, {"six_parts_blocked", false}, {"six_parts_buildable", true}}) {
    d.graphs.push_back(graph::grace_graph_of_assembly(geometry::read_assembly(test::sample_design(name)), cache));
    d.ids.push_back(name);
    d.feasible.push_back(feasible);
  }
  return d;
}

TEST(FeasibilityScorer, AnEnsembleOfOneModelTwiceIsThatModelStandardised) {
  geometry::SegmentedMeshCache cache;
  const Designs val = five_and_six_part_samples(cache);
  const analysis::FeasibilityModel model = analysis::FeasibilityModel::load(test::shipped_model());
  const analysis::EnsembleModel ensemble = analysis::EnsembleModel::fit(shipped_twice(), {"a", "b"}, val.graphs, val.ids, val.feasible);
  const analysis::FeasibilityScorer& one = model;
  const analysis::FeasibilityScorer& both = ensemble;

  // Scores: (s − mean) / std over the val designs, the members' own beside.
  const std::vector<analysis::FeasibilityScore> s = one.score(val.graphs, val.ids), e = both.score(val.graphs, val.ids);
  double mean = 0.0, square = 0.0;
  for (const auto& x : s) mean += x.score / 4.0;
  for (const auto& x : s) square += (x.score - mean) * (x.score - mean);
  const double std_dev = std::sqrt(square / 4.0);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(e[i].score, (s[i].score - mean) / std_dev, 1e-9) << val.ids[i];
    EXPECT_EQ(e[i].member_scores, std::vector<double>({s[i].score, s[i].score}));
    EXPECT_TRUE(s[i].member_scores.empty());
    EXPECT_EQ(e[i].feasible, e[i].score >= both.threshold());
  }

  // Feature gradients: the member's divided by std.
  const graph::GraceGraph& g = val.graphs[1];
  const graph::GraceFeatureGradient member = one.score_feature_gradient(g), combined = both.score_feature_gradient(g);
  EXPECT_TRUE(combined.part.isApprox(member.part / std_dev, 1e-9));
  EXPECT_TRUE(combined.surface.isApprox(member.surface / std_dev, 1e-9));
  EXPECT_TRUE(combined.edge.isApprox(member.edge / std_dev, 1e-9));
  // … and the ensemble's own score changes as its gradient says: central differences of the
  // combined score in each part's extents and area, steps of 0.05 of each feature's spread (the
  // scores are float32).
  for (Eigen::Index p = 0; p < g.part_features.rows(); ++p) {
    for (const Eigen::Index column : {0, 1, 2, 4}) {
      const double h = 0.05 * both.feature_normalisation().part_std(column);
      graph::GraceGraph plus = g, minus = g;
      plus.part_features(p, column) += h;
      minus.part_features(p, column) -= h;
      const double numeric = (both.score({plus}, {"+"})[0].score - both.score({minus}, {"-"})[0].score) / (2 * h);
      EXPECT_NEAR(combined.part(p, column), numeric, 0.05 * std::abs(numeric) + 2e-4 / std_dev) << "part " << p << ", column " << column;
    }
  }

  // The gradient map: the same parts by blame, sensitivities scaled by 1 / std.
  const geometry::Assembly design = geometry::read_assembly(test::sample_design("five_parts_buildable"));
  const analysis::GradientMap map_one = analysis::gradient_map(one, design, cache, {false, 0.5});
  const analysis::GradientMap map_both = analysis::gradient_map(both, design, cache, {false, 0.5});
  EXPECT_EQ(map_both.score_name, "ensemble of 2 standardised scores");
  EXPECT_EQ(analysis::parts_by_sensitivity(map_both), analysis::parts_by_sensitivity(map_one));
  for (std::size_t p = 0; p < map_one.parts.size(); ++p) {
    EXPECT_NEAR(map_both.parts[p].sensitivity, map_one.parts[p].sensitivity / std_dev, 1e-9 * (1.0 + map_one.parts[p].sensitivity)) << p;
  }
}

TEST(FeasibilityScorer, LoadsAModelOrAnEnsembleFromItsFolder) {
  geometry::SegmentedMeshCache cache;
  const Designs val = five_and_six_part_samples(cache);
  const analysis::FeasibilityModel model = analysis::FeasibilityModel::load(test::shipped_model());
  test::TemporaryFolder folder;
  analysis::EnsembleModel::fit(shipped_twice(), {"a", "b"}, val.graphs, val.ids, val.feasible).save(folder.path() / "ensemble");
  EXPECT_EQ(analysis::load_feasibility_scorer(test::shipped_model())->score_name(), "log q");
  const auto ensemble = analysis::load_feasibility_scorer(folder.path() / "ensemble");
  EXPECT_EQ(ensemble->score_name(), "ensemble of 2 standardised scores");
  EXPECT_TRUE(ensemble->has_domain());
  EXPECT_EQ(ensemble->part_catalog().type_names(), model.part_catalog().type_names());
}

}  // namespace
}  // namespace feasiflow
