// The one-class baselines on embeddings and the supervised ceiling, against answers worked by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "analysis/baselines/deep_svdd.h"
#include "analysis/model/gaussian_likelihood_ratio.h"
#include "analysis/baselines/isolation_forest.h"
#include "analysis/baselines/knn_distance.h"
#include "analysis/model/mahalanobis_distance.h"
#include "analysis/model/score_ensemble.h"
#include "analysis/baselines/supervised_svm.h"
#include "analysis/metrics/roc.h"
#include "common/input_error.h"

namespace feasiflow {
namespace {

std::vector<double> values(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// Val scores {1, 2, 3, NaN} and {10, 30, 50, 30}: the NaN is left out, so the means are 2 and 30
// and the population standard deviations √(2/3) and √200. A design scored (3, 10) gets
// ½ (1/√(2/3) − 20/√200), one at the means 0; a test score of −∞ ranks lowest.
TEST(ScoreEnsemble, AveragesScoresStandardisedOnVal) {
  Eigen::MatrixXd val(4, 2), x(3, 2);
  val << 1, 10, 2, 30, 3, 50, std::numeric_limits<double>::quiet_NaN(), 30;
  const auto e = analysis::ScoreEnsemble::fit(val);
  EXPECT_NEAR(e.mean()(0), 2.0, 1e-12);
  EXPECT_NEAR(e.std_dev()(0), std::sqrt(2.0 / 3.0), 1e-12);
  EXPECT_NEAR(e.mean()(1), 30.0, 1e-12);
  EXPECT_NEAR(e.std_dev()(1), std::sqrt(800.0 / 4.0), 1e-12);
  x << 3, 10, 2, 30, -std::numeric_limits<double>::infinity(), 50;
  const Eigen::VectorXd s = e.score(x);
  EXPECT_NEAR(s(0), 0.5 * (1.0 / std::sqrt(2.0 / 3.0) - 20.0 / std::sqrt(200.0)), 1e-12);
  EXPECT_NEAR(s(1), 0.0, 1e-12);
  EXPECT_EQ(s(2), -std::numeric_limits<double>::infinity());
}

// An affine change of one member's scale (a model in other units) leaves the ensemble as it was; a
// member without spread is refused.
TEST(ScoreEnsemble, IgnoresEachMembersUnitsAndRefusesAConstantOne) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd val(50, 2), x(20, 2);
  for (Eigen::Index i = 0; i < val.size(); ++i) val.data()[i] = normal(rng);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = normal(rng);
  Eigen::MatrixXd val_scaled = val, x_scaled = x;
  val_scaled.col(1) = 1000.0 * val.col(1).array() - 7.0;
  x_scaled.col(1) = 1000.0 * x.col(1).array() - 7.0;
  const Eigen::VectorXd a = analysis::ScoreEnsemble::fit(val).score(x), b = analysis::ScoreEnsemble::fit(val_scaled).score(x_scaled);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-9);
  Eigen::MatrixXd constant = val;
  constant.col(1).setConstant(4.0);
  try {
    analysis::ScoreEnsemble::fit(constant);
    ADD_FAILURE() << "a member without spread was accepted";
  } catch (const analysis::ScoreEnsemble::DegenerateMember& e) {
    EXPECT_EQ(e.column, 1);
  }
}

// Feasible {(±2, 0), (0, ±1)} (mean 0, covariance diag(8/3, 2/3), precision P = diag(3/8, 3/2)) and
// its near-misses the same shifted by μ = (1, 0): with equal covariances the log ratio is linear,
// 0.5 (−xᵀPx + (x − μ)ᵀP(x − μ)) = −μᵀPx + μᵀPμ / 2 = −3/8 x₁ + 3/16, whatever x₂.
TEST(GaussianLikelihoodRatio, LogRatioOfTheTwoGaussians) {
  Eigen::MatrixXd feasible(4, 2), x(3, 2);
  feasible << 2, 0, -2, 0, 0, 1, 0, -1;
  const Eigen::MatrixXd background = feasible.rowwise() + Eigen::RowVector2d(1, 0);
  x << 0, 0, 1, 0, 0, 5;
  const Eigen::VectorXd s = analysis::GaussianLikelihoodRatio::fit(feasible, background, 0.0).score(x);
  EXPECT_NEAR(s(0), 3.0 / 16.0, 1e-9);
  EXPECT_NEAR(s(1), -3.0 / 16.0, 1e-9);
  EXPECT_NEAR(s(2), 3.0 / 16.0, 1e-9);
  // On val, feasible designs towards −x₁ and near-misses towards +x₁: ranked perfectly, λ from the grid.
  Eigen::MatrixXd val(4, 2);
  val << -1, 0, -0.5, 2, 1.5, 0, 2, -1;
  const auto chosen = analysis::GaussianLikelihoodRatio::fit_on_val(feasible, background, val, {true, true, false, false}, {0.1, 1.0});
  EXPECT_DOUBLE_EQ(chosen.val_auroc(), 1.0);
  EXPECT_TRUE(chosen.shrinkage() == 0.1 || chosen.shrinkage() == 1.0);
}

// The analytic gradient against central differences, and a JSON round trip that scores alike; a
// precision of the wrong shape or asymmetric is refused naming the field.
TEST(GaussianLikelihoodRatio, GradientAndJsonRoundTrip) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd feasible(40, 3), background(60, 3), x(5, 3);
  for (Eigen::Index i = 0; i < feasible.size(); ++i) feasible(i) = n(rng);
  for (Eigen::Index i = 0; i < background.size(); ++i) background(i) = 1.5 * n(rng) + 0.5;
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = 2.0 * n(rng);
  const auto ratio = analysis::GaussianLikelihoodRatio::fit(feasible, background, 0.1);
  const Eigen::MatrixXd g = ratio.gradient(x);
  ASSERT_EQ(g.rows(), 5);
  ASSERT_EQ(g.cols(), 3);
  constexpr double h = 1e-5;
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    for (Eigen::Index c = 0; c < x.cols(); ++c) {
      Eigen::MatrixXd plus = x.row(r), minus = x.row(r);
      plus(0, c) += h;
      minus(0, c) -= h;
      EXPECT_NEAR(g(r, c), (ratio.score(plus)(0) - ratio.score(minus)(0)) / (2 * h), 1e-6) << r << ", " << c;
    }
  }
  const auto copy = analysis::GaussianLikelihoodRatio::from_json(nlohmann::json::parse(ratio.to_json().dump()), "ratio.json");
  EXPECT_EQ(copy.score(x), ratio.score(x));
  EXPECT_EQ(copy.shrinkage(), 0.1);
  nlohmann::json short_precision = ratio.to_json();
  short_precision["background"]["precision"].erase(2);
  EXPECT_THROW(
      {
        try {
          analysis::GaussianLikelihoodRatio::from_json(short_precision, "ratio.json");
        } catch (const common::InputError& e) {
          EXPECT_EQ(e.field(), "background.precision");
          throw;
        }
      },
      common::InputError);
  nlohmann::json asymmetric = ratio.to_json();
  asymmetric["feasible"]["precision"][0][1] = asymmetric["feasible"]["precision"][0][1].get<double>() + 1.0;
  EXPECT_THROW(analysis::GaussianLikelihoodRatio::from_json(asymmetric, "ratio.json"), common::InputError);
  nlohmann::json not_finite = ratio.to_json();
  not_finite["feasible"]["mean"][1] = "nan";
  EXPECT_THROW(analysis::GaussianLikelihoodRatio::from_json(not_finite, "ratio.json"), common::InputError);
}

// Train {0, 10} standardises to {−1, 1}: x = 5 is at 0, 1 from either (score −1); x = 20 is at 3,
// 2 from the nearer; with k = 2 the mean of 1 and 1, and of 2 and 4.
TEST(KnnDistance, MeanDistanceToTheNearestStandardisedTrainingVectors) {
  Eigen::MatrixXd train(2, 1), x(2, 1);
  train << 0, 10;
  x << 5, 20;
  const Eigen::VectorXd one = analysis::KnnDistance::fit(train, 1).score(x);
  EXPECT_NEAR(one(0), -1.0, 1e-12);
  EXPECT_NEAR(one(1), -2.0, 1e-12);
  const Eigen::VectorXd two = analysis::KnnDistance::fit(train, 2).score(x);
  EXPECT_NEAR(two(0), -1.0, 1e-12);
  EXPECT_NEAR(two(1), -3.0, 1e-12);
  EXPECT_EQ(analysis::KnnDistance::fit(train, 50).k(), 2);  // clamped to the training set
}

// Train {(±2, 0), (0, ±1)}: mean 0, covariance diag(8/3, 2/3) (n − 1 = 3), so (2, 0) and (0, 1)
// are both at squared distance 1.5, and the mean at 0.
TEST(MahalanobisDistance, SquaredDistanceUnderTheTrainingCovariance) {
  Eigen::MatrixXd train(4, 2), x(3, 2);
  train << 2, 0, -2, 0, 0, 1, 0, -1;
  x << 2, 0, 0, 1, 0, 0;
  const Eigen::VectorXd s = analysis::MahalanobisDistance::fit(train, 0.0).score(x);
  EXPECT_NEAR(s(0), -1.5, 1e-9);
  EXPECT_NEAR(s(1), -1.5, 1e-9);
  EXPECT_NEAR(s(2), 0.0, 1e-12);
  // Shrinkage λ adds λ·tr(Σ)/d = λ·5/3 to each variance.
  const Eigen::VectorXd shrunk = analysis::MahalanobisDistance::fit(train, 0.3).score(x);
  EXPECT_NEAR(shrunk(0), -4.0 / (8.0 / 3.0 + 0.5), 1e-9);
}

// Trained on a Gaussian cloud in 10 dimensions, Deep SVDD maps points of the cloud nearer its centre
// than points of a cloud shifted by 1.5 σ in every coordinate (AUROC near 1; a shift this size
// leaves the two clouds overlapping in each coordinate alone), training pulls the cloud in, and the
// same seed gives the same network.
TEST(DeepSvdd, FeasibleCloudScoresAboveAShiftedOne) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto cloud = [&](Eigen::Index n, double shift) {
    Eigen::MatrixXd x(n, 10);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < 10; ++j) x(i, j) = noise(rng) + shift;
    return x;
  };
  const Eigen::MatrixXd train = cloud(400, 0.0), inliers = cloud(100, 0.0), outliers = cloud(100, 1.5);
  analysis::DeepSvddOptions options;
  options.epochs = 40;
  const analysis::DeepSvdd svdd = analysis::DeepSvdd::fit(train, options);
  Eigen::MatrixXd test(200, 10);
  test << inliers, outliers;
  std::vector<bool> positive(200, false);
  std::fill(positive.begin(), positive.begin() + 100, true);
  EXPECT_GT(analysis::auroc(values(svdd.score(test)), positive), 0.95);
  options.epochs = 1;
  EXPECT_LT(svdd.train_objective(), analysis::DeepSvdd::fit(train, options).train_objective());
  options.epochs = 40;
  EXPECT_EQ(analysis::DeepSvdd::fit(train, options).score(test), svdd.score(test));
  EXPECT_THROW(analysis::DeepSvdd::fit(train.topRows(1)), std::invalid_argument);
}

// A point far from a Gaussian cloud is isolated in fewer splits than the cloud's centre; the same
// seed gives the same forest.
TEST(IsolationForest, OutliersHaveShorterPaths) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  Eigen::MatrixXd train(500, 3);
  for (Eigen::Index i = 0; i < train.rows(); ++i)
    for (Eigen::Index j = 0; j < 3; ++j) train(i, j) = noise(rng);
  Eigen::MatrixXd x(2, 3);
  x << 0, 0, 0, 8, -8, 8;
  const Eigen::VectorXd s = analysis::IsolationForest::fit(train).score(x);
  EXPECT_GT(s(0), s(1) + 3.0);
  EXPECT_EQ(analysis::IsolationForest::fit(train).score(x), s);
  // The expected path of a point inside a 256-point sample is near c(256) ≈ 10.2.
  EXPECT_GT(s(0), 7.0);
  EXPECT_LT(s(1), 6.0);
}

// Two separated clusters: the classifier ranks held-out points perfectly, positives higher.
TEST(SupervisedSvm, SeparatesLabelledClustersTheRightWayUp) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.5);
  const auto cloud = [&](int n, double centre, Eigen::MatrixXd& x, std::vector<bool>& labels, bool label) {
    const auto r0 = x.rows();
    x.conservativeResize(r0 + n, 4);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < 4; ++j) x(r0 + i, j) = centre + noise(rng);
      labels.push_back(label);
    }
  };
  Eigen::MatrixXd train(0, 4), test(0, 4);
  std::vector<bool> train_labels, test_labels;
  cloud(40, 2.0, train, train_labels, true);
  cloud(40, -2.0, train, train_labels, false);
  cloud(20, 2.0, test, test_labels, true);
  cloud(20, -2.0, test, test_labels, false);
  EXPECT_DOUBLE_EQ(analysis::auroc(values(analysis::SupervisedSvm::fit(train, train_labels).score(test)), test_labels), 1.0);
  EXPECT_THROW(analysis::SupervisedSvm::fit(train.topRows(40), std::vector<bool>(40, true)), std::invalid_argument);
}

}  // namespace
}  // namespace feasiflow
