// Gradient maps on the shipped sample designs with the shipped small model.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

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

// ∂log q/∂(edge feature) from autograd against a central difference of log q with that feature
// (both directions of an undirected edge) changed in the graph.

TEST(GradientMap, FeatureGradientMatchesFiniteDifferences) {
  geometry::SegmentedMeshCache cache;
  const graph::GraceGraph g = graph::grace_graph_of_assembly(test::sample_assembly("frame"), cache);
  const Eigen::VectorXd weight = model().flow.log_q_gradient(model().encoder.embed({g})).row(0).transpose();
  const graph::GraceFeatureGradient gradient = model().encoder.embedding_gradient(g, weight);
  const auto names = graph::grace_edge_feature_names();
  const auto column = std::find(names.begin(), names.end(), "min_distance_mm") - names.begin();
  int checked = 0;
  for (Eigen::Index e = 0; e < g.surface_edges.rows() && checked < 4; e += 7) {
    if (g.surface_part[g.surface_edges(e, 0)] == g.surface_part[g.surface_edges(e, 1)]) continue;
    // The reverse edge carries the same distance.
    Eigen::Index reverse = -1;
    for (Eigen::Index r = 0; r < g.surface_edges.rows(); ++r) {
      if (g.surface_edges(r, 0) == g.surface_edges(e, 1) && g.surface_edges(r, 1) == g.surface_edges(e, 0)) reverse = r;
    }
    ASSERT_GE(reverse, 0);
    const double h = 0.05 * model().encoder.normalisation().edge_std(column);
    graph::GraceGraph plus = g, minus = g;
    for (Eigen::Index r : {e, reverse}) plus.edge_features(r, column) += h, minus.edge_features(r, column) -= h;
    const double numeric = (model().score({plus}, {"+"})[0].log_q - model().score({minus}, {"-"})[0].log_q) / (2 * h);
    const double analytic = gradient.edge(e, column) + gradient.edge(reverse, column);
    EXPECT_NEAR(analytic, numeric, 0.05 * std::abs(numeric) + 2e-4) << "edge " << e;
    ++checked;
  }
  EXPECT_EQ(checked, 4);
}

// Moving a part by a small step changes the model's score as the translation gradient predicts.
// The chain rule linearises the score in the features over the features' change in a ±0.5 mm move;
// distances from sampled points and the contact test are piecewise functions of the pose, so a
// second-order error remains. On the 5- and 6-part samples, with more contacts and the shipped
// paper-size flow sharper there, it exceeds any useful tolerance, so the chain rule is checked on
// l_joint, where log q is nearly linear over the move: the direction of the whole gradient, the
// sign of each clear component and each magnitude within 25 %.
void expect_translation_gradient_predicts_the_score(const analysis::FeasibilityModel& m) {
  geometry::SegmentedMeshCache cache;
  const geometry::Assembly design = test::sample_assembly("l_joint");
  const auto score = [&](const geometry::Assembly& a) { return m.score({graph::grace_graph_of_assembly(a, cache)}, {a.name})[0].score; };
  const analysis::GradientMap map = analysis::gradient_map(m, design, cache);
  ASSERT_EQ(map.parts.size(), design.parts.size());
  EXPECT_EQ(map.score_name, m.score_name());
  EXPECT_NEAR(map.score.score, score(design), 1e-9);
  std::vector<double> predicted, numeric;
  for (const auto& part : map.parts) {
    for (int axis = 0; axis < 2; ++axis) {
      Eigen::Vector2d step = Eigen::Vector2d::Zero();
      step(axis) = 0.5;
      predicted.push_back(part.score_per_mm(axis));
      numeric.push_back((score(geometry::moved(design, part.part, step)) - score(geometry::moved(design, part.part, -step))) / 1.0);
      const double p = predicted.back(), n = numeric.back();
      if (std::abs(n) > 1e-3) {
        EXPECT_GT(p * n, 0.0) << part.id << " axis " << axis;
      }
      EXPECT_NEAR(p, n, 0.25 * std::abs(n) + 5e-4) << part.id << " axis " << axis;
    }
  }
  const Eigen::Map<const Eigen::VectorXd> p(predicted.data(), static_cast<Eigen::Index>(predicted.size())),
      n(numeric.data(), static_cast<Eigen::Index>(numeric.size()));
  EXPECT_GT(p.dot(n) / (p.norm() * n.norm()), 0.98);
  EXPECT_GT(n.cwiseAbs().maxCoeff(), 5e-3);  // not a flat design, where float32 noise would dominate
}

TEST(GradientMap, TranslationGradientPredictsTheChangeOfLogQ) {
  geometry::SegmentedMeshCache cache;
  const geometry::Assembly design = test::sample_assembly("l_joint");
  EXPECT_NEAR(analysis::gradient_map(model(), design, cache, {false, 0.5}).score.log_q, log_q(design, cache), 1e-9);
  expect_translation_gradient_predicts_the_score(model());
}

// A model scored by its near-miss ratio is explained by the ratio's gradient: two Gaussians about
// the sample's own embedding (the near-misses' shifted along a random direction), so the ratio is
// far from flat there.
TEST(GradientMap, ANearMissRatioModelIsExplainedByTheRatiosGradient) {
  geometry::SegmentedMeshCache cache;
  analysis::FeasibilityModel m = analysis::FeasibilityModel::load(test::source_path("samples/data/model"));
  const Eigen::RowVectorXd centre = m.embed({graph::grace_graph_of_assembly(test::sample_assembly("l_joint"), cache)}).row(0);
  std::mt19937 rng(2);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::RowVectorXd shift(centre.size());
  for (Eigen::Index c = 0; c < shift.size(); ++c) shift(c) = 0.05 * n(rng);
  Eigen::MatrixXd feasible(400, centre.size()), background(400, centre.size());
  for (Eigen::Index r = 0; r < 400; ++r) {
    for (Eigen::Index c = 0; c < centre.size(); ++c) {
      feasible(r, c) = centre(c) + 0.1 * n(rng);
      background(r, c) = centre(c) + shift(c) + 0.1 * n(rng);
    }
  }
  m.near_miss_ratio = analysis::GaussianLikelihoodRatio::fit(feasible, background, 0.1);
  expect_translation_gradient_predicts_the_score(m);
}

TEST(GradientMap, AggregatesCoverEveryPartSurfaceAndPartPair) {
  geometry::SegmentedMeshCache cache;
  const geometry::Assembly l_joint = test::sample_assembly("l_joint");
  const analysis::GradientMap map = analysis::gradient_map(model(), l_joint, cache, {false, 0.5});
  const graph::GraceGraph g = graph::grace_graph_of_assembly(l_joint, cache);
  EXPECT_EQ(map.surfaces.size(), static_cast<std::size_t>(g.surface_features.rows()));
  // Part sensitivities are the sums of their parts: own features, surfaces, half of shared edges.
  double parts = 0, pieces = 0;
  for (const auto& p : map.parts) parts += p.sensitivity;
  for (const auto& s : map.surfaces) pieces += s.sensitivity;
  for (const auto& c : map.contacts) pieces += c.sensitivity;
  EXPECT_GE(parts, pieces - 1e-9);
  // The three L-joint contacts (worked out in the geometry tests) are the three in-contact pairs.
  int in_contact = 0;
  for (const auto& c : map.contacts) in_contact += c.in_contact && c.part_a != c.part_b;
  EXPECT_EQ(in_contact, 3);
  const auto order = analysis::parts_by_sensitivity(map);
  for (std::size_t i = 1; i < order.size(); ++i) EXPECT_GE(map.parts[order[i - 1]].sensitivity, map.parts[order[i]].sensitivity);
}

}  // namespace
}  // namespace feasiflow
