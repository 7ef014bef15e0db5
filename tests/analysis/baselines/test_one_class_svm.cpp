#include <gtest/gtest.h>

#include <random>

#include "analysis/baselines/one_class_svm.h"
#include "analysis/metrics/roc.h"
#include "analysis/metrics/threshold.h"

namespace feasiflow {
namespace {

// Scores 6 5 4 3 2 1 with labels + + − + − −. ROC vertices (FPR, TPR): (0, ⅓) at 6, (0, ⅔) at 5,
// (⅓, ⅔) at 4, (⅓, 1) at 3, (⅔, 1) at 2, (1, 1) at 1. J = TPR − FPR is largest (⅔) at 3.

Eigen::MatrixXd cluster(int n, int d, double centre, double spread, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, spread);
  Eigen::MatrixXd x(n, d);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < d; ++c) x(r, c) = centre + normal(rng);
  return x;
}

TEST(OneClassSvm, HigherScoresInsideTheTrainingClass) {
  const Eigen::MatrixXd train = cluster(200, 5, 1.0, 0.5, 1);
  const analysis::OneClassSvm svm = analysis::OneClassSvm::fit(train, 0.1, 0.2);
  const Eigen::VectorXd inside = svm.score(cluster(50, 5, 1.0, 0.3, 2)), outside = svm.score(cluster(50, 5, 4.0, 0.3, 3));
  EXPECT_GT(inside.minCoeff(), outside.maxCoeff());
  EXPECT_GT(inside.mean(), 0.0);   // inside the ν-boundary
  EXPECT_LT(outside.mean(), 0.0);  // outside it
}

TEST(OneClassSvm, GridSearchPicksTheBestValidationAuroc) {
  const Eigen::MatrixXd train = cluster(150, 4, 0.0, 1.0, 4);
  Eigen::MatrixXd val(100, 4);
  val << cluster(50, 4, 0.0, 1.0, 5), cluster(50, 4, 1.5, 1.0, 6);
  std::vector<bool> positive(100, false);
  std::fill(positive.begin(), positive.begin() + 50, true);
  analysis::OneClassSvmGrid grid;
  grid.nu = {0.1, 0.5};
  grid.gamma_factor = {0.1, 3.0};
  const analysis::OneClassSvm best = analysis::OneClassSvm::fit_on_grid(train, val, positive, grid);
  for (double nu : grid.nu) {
    for (double factor : grid.gamma_factor) {
      const Eigen::VectorXd s = analysis::OneClassSvm::fit(train, nu, factor / 4).score(val);
      EXPECT_LE(analysis::auroc({s.data(), s.data() + s.size()}, positive), best.choice().val_auroc + 1e-12);
    }
  }
  EXPECT_GT(best.choice().val_auroc, 0.8);
}

}  // namespace
}  // namespace feasiflow
