// Gradient maps and counterfactuals on the shipped sample designs with the shipped small model.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/explanations/counterfactual.h"
#include "analysis/explanations/diagnosis.h"
#include "analysis/explanations/gradient_map.h"
#include "graph/grace_features.h"
#include "graph/planner/assembly_planner.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

const analysis::FeasibilityModel& model() {
  static const analysis::FeasibilityModel m = analysis::FeasibilityModel::load(test::source_path("samples/data/model"));
  return m;
}

geometry::Assembly sample(const std::string& name) { return geometry::read_assembly(test::source_path("samples/data/assemblies/" + name)); }

double log_q(const geometry::Assembly& a, geometry::SegmentedMeshCache& cache) {
  return model().score({graph::grace_graph_of_assembly(a, &cache)}, {a.name})[0].log_q;
}

// ∂log q/∂(edge feature) from autograd against a central difference of log q with that feature
// (both directions of an undirected edge) changed in the graph.
TEST(GradientMap, FeatureGradientMatchesFiniteDifferences) {
  geometry::SegmentedMeshCache cache;
  const graph::GraceGraph g = graph::grace_graph_of_assembly(sample("frame"), &cache);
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

// Moving a part by a small step changes log q as the translation gradient predicts. The chain rule
// linearises log q in the features over the features' change in a ±0.5 mm move; distances from
// sampled points and the contact test are piecewise functions of the pose, so a second-order error
// remains (up to about 20 % per component on this design): the check is on the direction of the
// whole gradient, the sign of each clear component and each magnitude within 25 %.
TEST(GradientMap, TranslationGradientPredictsTheChangeOfLogQ) {
  geometry::SegmentedMeshCache cache;
  const geometry::Assembly frame = sample("frame");
  const analysis::GradientMap map = analysis::gradient_map(model(), frame, cache);
  ASSERT_EQ(map.parts.size(), frame.parts.size());
  EXPECT_NEAR(map.score.log_q, log_q(frame, cache), 1e-9);
  std::vector<double> predicted, numeric;
  for (const auto& part : map.parts) {
    for (int axis = 0; axis < 2; ++axis) {
      Eigen::Vector2d step = Eigen::Vector2d::Zero();
      step(axis) = 0.5;
      predicted.push_back(part.log_q_per_mm(axis));
      numeric.push_back((log_q(analysis::moved(frame, part.part, step), cache) - log_q(analysis::moved(frame, part.part, -step), cache)) / 1.0);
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

TEST(GradientMap, AggregatesCoverEveryPartSurfaceAndPartPair) {
  geometry::SegmentedMeshCache cache;
  const geometry::Assembly l_joint = sample("l_joint");
  const analysis::GradientMap map = analysis::gradient_map(model(), l_joint, cache, {false, 0.5});
  const graph::GraceGraph g = graph::grace_graph_of_assembly(l_joint, &cache);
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

TEST(Counterfactual, MovesStayWithinBudgetAndTheVerdictIsThePlanners) {
  geometry::SegmentedMeshCache cache;
  for (const char* name : {"floating_part", "frame"}) {
    const geometry::Assembly design = sample(name);
    analysis::CounterfactualOptions options;
    options.max_moves = 3;
    options.max_total_mm = 60;
    for (const bool random : {false, true}) {
      SCOPED_TRACE(std::string(name) + (random ? " random" : " gradient"));
      const analysis::Counterfactual c = random ? analysis::random_counterfactual(model(), design, cache, options)
                                                : analysis::search_counterfactual(model(), design, cache, options);
      EXPECT_LE(c.total_mm, options.max_total_mm + 1e-9);
      EXPECT_LE(c.moves.size(), 3u);
      const geometry::AssemblyGeometry changed = geometry::derive_assembly_geometry(c.design, {}, &cache);
      EXPECT_FALSE(analysis::parts_interpenetrate(changed, options.robot.touch_tolerance_mm));
      EXPECT_LE(analysis::contact_components(changed),
                analysis::contact_components(geometry::derive_assembly_geometry(design, {}, &cache)));
      EXPECT_NEAR(c.log_q_after, log_q(c.design, cache), 1e-9);
      // Both ask the planner about the design as given, then within the same budget of runs.
      EXPECT_GE(c.planner_runs, 1);
      EXPECT_LE(c.planner_runs, options.max_planner_runs);
      // Unless the planner accepted a design on the way, the search returns the best it saw.
      if (!random && !c.verified) {
        EXPECT_GE(c.log_q_after, c.log_q_before);
      }
      // The verdict is the planner's on the changed design.
      if (c.planner_status) {
        graph::AssemblyPlanner planner(options.robot);
        EXPECT_EQ(planner.plan(changed).status, *c.planner_status);
        EXPECT_EQ(c.verified, *c.planner_status == graph::PlanStatus::feasible);
      } else {
        EXPECT_FALSE(c.verified);
      }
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
    const analysis::Counterfactual frame = search(sample("frame"));
    EXPECT_TRUE(frame.verified);
    EXPECT_TRUE(frame.moves.empty());
    EXPECT_EQ(frame.planner_runs, 1);
    options.max_planner_runs = 1;
    const analysis::Counterfactual floating = search(sample("floating_part"));
    EXPECT_FALSE(floating.verified);
    EXPECT_EQ(floating.planner_status, graph::PlanStatus::infeasible);
    EXPECT_TRUE(floating.moves.empty());
    EXPECT_EQ(floating.planner_runs, 1);
    EXPECT_DOUBLE_EQ(floating.log_q_after, floating.log_q_before);
  }
}

// The walk does not depend on the planner, and the planner judges its designs in a fixed order
// (the search's from the highest log q down, the random baseline's from the farthest moved back),
// stopping at the first it accepts: a smaller budget of runs sees a prefix of the same verdicts.
TEST(Counterfactual, ASmallerPlannerBudgetJudgesAPrefixOfTheSameDesigns) {
  geometry::SegmentedMeshCache cache;
  const geometry::Assembly design = sample("floating_part");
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
    if (two.verified) {
      EXPECT_TRUE(seven.verified);
      EXPECT_EQ(seven.planner_runs, 2);
      EXPECT_NEAR(seven.total_mm, two.total_mm, 1e-9);
    } else if (!random) {
      // Two runs judge the walk's design of highest log q, and more runs go on to lower ones.
      EXPECT_GT(two.log_q_after, two.log_q_before);
      EXPECT_EQ(two.planner_status, graph::PlanStatus::infeasible);
      EXPECT_LE(seven.log_q_after, two.log_q_after + 1e-9);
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
  const geometry::Assembly pulled = analysis::moved(sample("l_joint"), 0, {0, -40});
  graph::AssemblyPlanner planner{graph::RobotConfig{}};
  const auto buildable = [&](const geometry::Assembly& design) {
    return planner.plan(geometry::derive_assembly_geometry(design, {}, &cache)).status == graph::PlanStatus::feasible;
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
  EXPECT_NEAR(kept.log_q_after, log_q(kept.design, cache), 1e-9);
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
      if (k != m) design = analysis::moved(design, part_index(kept.moves[k].part), kept.moves[k].translation_mm);
    }
    EXPECT_FALSE(buildable(design));
  }
}

TEST(Counterfactual, ContactComponents) {
  geometry::SegmentedMeshCache cache;
  EXPECT_EQ(analysis::contact_components(geometry::derive_assembly_geometry(sample("l_joint"), {}, &cache)), 1);
  EXPECT_EQ(analysis::contact_components(geometry::derive_assembly_geometry(sample("floating_part"), {}, &cache)), 2);
  EXPECT_EQ(analysis::contact_components(geometry::derive_assembly_geometry(analysis::moved(sample("l_joint"), 0, {0, -300}), {}, &cache)), 2);
}

TEST(Counterfactual, InterpenetrationIsDetected) {
  geometry::SegmentedMeshCache cache;
  const geometry::Assembly l_joint = sample("l_joint");
  EXPECT_FALSE(analysis::parts_interpenetrate(geometry::derive_assembly_geometry(l_joint, {}, &cache), 0.2));
  // Shift the second part 10 mm into the first one's place.
  const geometry::Assembly overlapping = analysis::moved(l_joint, 1, l_joint.parts[0].pose.translation().head<2>() -
                                                                         l_joint.parts[1].pose.translation().head<2>());
  EXPECT_TRUE(analysis::parts_interpenetrate(geometry::derive_assembly_geometry(overlapping, {}, &cache), 0.2));
}

TEST(Diagnosis, ReadsBothReasonFormsAndComparesWithTheMostBlamedPart) {
  const nlohmann::json label = nlohmann::json::parse(
      R"([[{"constraint": "gripper_collision", "part": "p1", "parts": ["p0"]}], [{"constraint": "x", "part": "p9"}]])");
  const nlohmann::json plan = {{"deepest_partial", {{"p0"}}}, {"blocked", label}};
  for (const auto& reasons : {label, plan}) {
    const auto r = analysis::blocking_reasons(reasons);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].part, "p1");
    EXPECT_EQ(r[0].constraint, graph::Constraint::gripper_collision);
    EXPECT_EQ(r[0].parts, std::vector<std::string>{"p0"});
  }
  EXPECT_TRUE(analysis::blocking_reasons(nlohmann::json()).empty());
  analysis::GradientMap map;
  map.parts.resize(3);
  map.parts[0].id = "p0", map.parts[1].id = "p1", map.parts[2].id = "p2";
  map.parts[0].sensitivity = 1, map.parts[1].sensitivity = 3, map.parts[2].sensitivity = 2;
  // Without translation gradients the sensitivity decides; with them, the steepest translation.
  EXPECT_EQ(analysis::diagnose(map, analysis::blocking_reasons(label)).most_blamed, "p1");
  map.parts[0].log_q_per_mm = {0.5, 0.0}, map.parts[1].log_q_per_mm = {0.0, -0.3}, map.parts[2].log_q_per_mm = {0.2, 0.2};
  EXPECT_EQ(analysis::diagnose(map, analysis::blocking_reasons(label)).most_blamed, "p0");
  map.parts[1].log_q_per_mm = {0.0, -0.6};
  const analysis::Diagnosis d = analysis::diagnose(map, analysis::blocking_reasons(label));
  EXPECT_EQ(d.most_blamed, "p1");
  EXPECT_EQ(d.named, (std::set<std::string>{"p0", "p1"}));
  EXPECT_TRUE(d.agree);
}

TEST(ExplainCommand, WritesTheMapAndALoadableCounterfactual) {
  test::TemporaryFolder folder;
  const auto r = test::run_cli({"explain", test::source_path("samples/data/assemblies/floating_part").string(), "--model",
                                test::source_path("samples/data/model").string(), "--out", folder.path().string(), "--plan", "--counterfactual"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("not_connected"), std::string::npos) << r.out;
  const auto doc = nlohmann::json::parse(test::read_text(folder.path() / "gradient_map.json"));
  EXPECT_EQ(doc["parts"].size(), 4u);
  EXPECT_TRUE(doc.contains("diagnosis"));
  if (doc["counterfactual"].contains("assembly")) {
    const auto plan = test::run_cli({"plan", (folder.path() / "counterfactual").string()});
    EXPECT_TRUE(plan.exit_code == 0 || plan.exit_code == 3) << plan.err;
    EXPECT_EQ(plan.exit_code == 0, doc["counterfactual"]["verified"].get<bool>());
  }
}

TEST(ExplainCommand, KeepsTheCounterfactualWithinTheGivenBudget) {
  test::TemporaryFolder folder;
  const auto r = test::run_cli({"explain", test::source_path("samples/data/assemblies/floating_part").string(), "--model",
                                test::source_path("samples/data/model").string(), "--out", folder.path().string(), "--counterfactual",
                                "--max-displacement", "25", "--planner-runs", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto c = nlohmann::json::parse(test::read_text(folder.path() / "gradient_map.json"))["counterfactual"];
  EXPECT_LE(c["total_mm"].get<double>(), 25.0 + 1e-9);
  EXPECT_LE(c["planner_runs"].get<int>(), 2);
  EXPECT_GE(c["planner_runs"].get<int>(), 1);
  const auto bad = test::run_cli({"explain", test::source_path("samples/data/assemblies/floating_part").string(), "--model",
                                  test::source_path("samples/data/model").string(), "--out", (folder.path() / "bad").string(), "--counterfactual",
                                  "--planner-runs", "0"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(folder.path() / "bad"));
}

}  // namespace
}  // namespace feasiflow
