// The simple-statistic baselines: the statistics of a hand-checked design, the two supervised
// learners on data with known structure, and the difficulty report.
#include <gtest/gtest.h>

#include <random>

#include "analysis/baselines/boosted_trees.h"
#include "analysis/baselines/difficulty.h"
#include "analysis/baselines/logistic_regression.h"
#include "analysis/metrics/roc.h"
#include "geometry/assembly.h"
#include "samples/dataset/design_statistics.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

std::vector<double> values(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

double statistic(const Eigen::RowVectorXd& s, const std::string& name) {
  const auto& names = samples::design_statistic_names(common::builtin_part_catalog());
  const auto it = std::find(names.begin(), names.end(), name);
  EXPECT_NE(it, names.end()) << name;
  return s(it - names.begin());
}

// The L joint (tests/graph: contacts of 968, 1280 and 1280 mm²; the bracket cannot go in last).
TEST(DesignStatistics, LJointByHand) {
  const geometry::Assembly a = geometry::read_assembly(test::sample_design("l_joint"));
  const Eigen::MatrixXd s = samples::design_statistics({&a}, graph::RobotConfig{}, common::builtin_part_catalog());
  ASSERT_EQ(s.cols(), static_cast<Eigen::Index>(samples::design_statistic_names(common::builtin_part_catalog()).size()));
  EXPECT_EQ(statistic(s.row(0), "parts"), 3);
  EXPECT_EQ(statistic(s.row(0), "count_profile_200"), 2);
  EXPECT_EQ(statistic(s.row(0), "count_profile_300"), 0);
  EXPECT_EQ(statistic(s.row(0), "count_angle_bracket"), 1);
  EXPECT_EQ(statistic(s.row(0), "contacts"), 3);
  EXPECT_NEAR(statistic(s.row(0), "contact_area_mm2"), 968 + 1280 + 1280, 1e-6);
  EXPECT_NEAR(statistic(s.row(0), "largest_contact_mm2"), 1280, 1e-6);
  EXPECT_EQ(statistic(s.row(0), "surfaces"), 20);
  EXPECT_EQ(statistic(s.row(0), "layers"), 0);
  EXPECT_NEAR(statistic(s.row(0), "height_mm"), 40, 1e-9);
  // Only the bracket has no clear way in once both profiles are placed.
  EXPECT_NEAR(statistic(s.row(0), "parts_that_cannot_go_last"), 1.0 / 3.0, 1e-12);
}

TEST(LogisticRegression, SeparatesALinearBoundaryAndNamesItsSign) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  Eigen::MatrixXd x(400, 2);
  std::vector<bool> positive;
  for (int i = 0; i < 400; ++i) {
    x(i, 0) = noise(rng);
    x(i, 1) = 100.0 * noise(rng);  // scale does not matter: inputs are standardised
    positive.push_back(x(i, 0) - x(i, 1) / 100.0 > 0.1 * noise(rng));
  }
  const auto model = analysis::LogisticRegression::fit(x, positive);
  EXPECT_GT(model.weights()(0), 0.0);
  EXPECT_LT(model.weights()(1), 0.0);
  EXPECT_GT(analysis::auroc(values(model.probability(x)), positive), 0.97);
  EXPECT_THROW(analysis::LogisticRegression::fit(x, std::vector<bool>(400, true)), std::invalid_argument);
}

// XOR: no linear model separates it; two levels of splits do.
TEST(BoostedTrees, LearnsAnInteractionALinearModelCannot) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd x(600, 2);
  std::vector<bool> positive;
  for (int i = 0; i < 600; ++i) {
    x(i, 0) = u(rng);
    x(i, 1) = u(rng);
    positive.push_back((x(i, 0) > 0) == (x(i, 1) > 0));
  }
  const double trees = analysis::auroc(values(analysis::BoostedTrees::fit(x, positive).log_odds(x)), positive);
  const double linear = analysis::auroc(values(analysis::LogisticRegression::fit(x, positive).probability(x)), positive);
  EXPECT_GT(trees, 0.97);
  EXPECT_LT(linear, 0.6);
}

// Column 0 separates the classes perfectly (reversed), column 1 is noise.
TEST(Difficulty, FindsTheStatisticThatGivesTheLabelsAway) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto split = [&](int n) {
    analysis::LabelledStatistics s;
    s.names = samples::design_statistic_names(common::builtin_part_catalog());
    s.x.resize(n, static_cast<Eigen::Index>(s.names.size()));
    for (int i = 0; i < n; ++i) {
      const bool feasible = i % 2 == 0;
      for (Eigen::Index c = 0; c < s.x.cols(); ++c) s.x(i, c) = noise(rng);
      s.x(i, 0) = feasible ? -1.0 - std::abs(noise(rng)) : 1.0 + std::abs(noise(rng));
      s.ids.push_back("d" + std::to_string(i));
      s.feasible.push_back(feasible);
      s.n_parts.push_back(i % 4 < 2 ? 5 : 6);
    }
    return s;
  };
  const analysis::DifficultyReport r = analysis::difficulty_report(split(200), split(200));
  ASSERT_EQ(r.groups.size(), 3u);  // 5, 6, all
  EXPECT_EQ(r.groups[0].part_count, "5");
  EXPECT_EQ(r.groups[2].part_count, "all");
  for (const auto& g : r.groups) {
    EXPECT_EQ(g.best.name, samples::design_statistic_names(common::builtin_part_catalog())[0]);
    EXPECT_DOUBLE_EQ(g.best.auroc, 1.0);
    EXPECT_FALSE(g.best.higher_means_feasible);
    EXPECT_LT(g.statistics[1].auroc, 0.65);
    EXPECT_GT(g.logistic_auroc, 0.99);
  }
  EXPECT_FALSE(r.within_bounds());
  const auto doc = analysis::to_json(r);
  EXPECT_EQ(doc["by_part_count"]["6"]["best_statistic"]["name"], samples::design_statistic_names(common::builtin_part_catalog())[0]);
  EXPECT_FALSE(doc["within_bounds"].get<bool>());
}

}  // namespace
}  // namespace feasiflow
