#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cstdio>
#include <random>

#include "analysis/discussion/cosine_similarity.h"
#include "analysis/discussion/likelihood_ablation.h"
#include "analysis/discussion/tsne.h"

namespace feasiflow {
namespace {

// k Gaussian clusters of m points in d dimensions, centres 8σ apart on random directions.
Eigen::MatrixXd clusters(int k, int m, int d, std::vector<int>& label, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd centres(k, d);
  for (int c = 0; c < k; ++c)
    for (int j = 0; j < d; ++j) centres(c, j) = normal(rng);
  centres = 8.0 * centres.rowwise().normalized();
  Eigen::MatrixXd x(k * m, d);
  label.clear();
  for (int c = 0; c < k; ++c) {
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < d; ++j) x(c * m + i, j) = centres(c, j) + normal(rng);
      label.push_back(c);
    }
  }
  return x;
}

// Fraction of points whose nearest neighbour in the map has their label.
double neighbour_agreement(const Eigen::MatrixXd& y, const std::vector<int>& label) {
  int agree = 0;
  for (int i = 0; i < y.rows(); ++i) {
    int best = -1;
    double best_d = 1e300;
    for (int j = 0; j < y.rows(); ++j) {
      const double d = (y.row(i) - y.row(j)).squaredNorm();
      if (j != i && d < best_d) best_d = d, best = j;
    }
    agree += label[i] == label[best];
  }
  return static_cast<double>(agree) / y.rows();
}

Eigen::MatrixXd pca_2d(const Eigen::MatrixXd& x) {
  const Eigen::MatrixXd centred = x.rowwise() - x.colwise().mean();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinV);
  return centred * svd.matrixV().leftCols(2);
}

using analysis::TsneOptions;

// The threshold: a map must keep neighbourhoods at least as well as the best linear map (PCA to
// 2-D, which already separates well-apart clusters) and reach 0.95, the level t-SNE maps of
// clustered data reach in the literature; a random map scores about 0.5.
void expect_good_map(TsneOptions::Method method) {
  std::vector<int> label;
  const Eigen::MatrixXd x = clusters(4, 60, 20, label, 3);
  analysis::TsneOptions options;
  options.method = method;
  options.iterations = 600;
  const Eigen::MatrixXd y = analysis::tsne(x, options);
  const double t = analysis::trustworthiness(x, y, 10);
  EXPECT_GE(t, 0.95);
  EXPECT_GE(t, analysis::trustworthiness(x, pca_2d(x), 10) - 0.01);
  EXPECT_GE(neighbour_agreement(y, label), 0.98);
  Eigen::MatrixXd random = Eigen::MatrixXd::Random(x.rows(), 2);
  EXPECT_LT(analysis::trustworthiness(x, random, 10), 0.7);
  // Seeded: the same map again.
  EXPECT_EQ(analysis::tsne(x, options), y);
}

TEST(Tsne, ExactMapKeepsClusters) { expect_good_map(TsneOptions::Method::exact); }
TEST(Tsne, BarnesHutMapKeepsClusters) { expect_good_map(TsneOptions::Method::barnes_hut); }

TEST(Tsne, TrustworthinessOfAPerfectMapIsOne) {
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(40, 2);
  EXPECT_DOUBLE_EQ(analysis::trustworthiness(x, x, 5), 1.0);
  EXPECT_THROW(analysis::trustworthiness(x, x, 20), std::invalid_argument);
}

TEST(CosineSimilarity, BlocksByHand) {
  // Feasible: (1,0), (1,1)/√2·2 ; infeasible: (0,1), (−1,0). Ordered feasible first.
  Eigen::MatrixXd x(4, 2);
  x << 0, 1, 1, 0, -1, 0, 2, 2;
  const auto s = analysis::cosine_similarity(x, {false, true, false, true});
  EXPECT_EQ(s.order, (std::vector<std::size_t>{1, 3, 0, 2}));
  EXPECT_EQ(s.n_feasible, 2u);
  EXPECT_NEAR(s.within_feasible, std::sqrt(0.5), 1e-12);     // (1,0)·(1,1)/√2
  EXPECT_NEAR(s.within_infeasible, 0.0, 1e-12);              // (0,1)·(−1,0)
  // Between: (1,0)·(0,1)=0, (1,0)·(−1,0)=−1, (1,1)/√2·(0,1)=√½, (1,1)/√2·(−1,0)=−√½ → −¼.
  EXPECT_NEAR(s.between, -0.25, 1e-12);
  EXPECT_NEAR(s.matrix(0, 1), std::sqrt(0.5), 1e-12);
}

TEST(LikelihoodAblation, StatisticsHistogramsAndOverlap) {
  // Feasible log q {0, 1, 2, 3}, infeasible {2, 3, 4, 5}; base = log q, log-det = 0 for all.
  const std::vector<double> log_q{0, 1, 2, 3, 2, 3, 4, 5}, zeros(8, 0.0);
  const std::vector<bool> feasible{true, true, true, true, false, false, false, false};
  const auto a = analysis::likelihood_ablation(log_q, log_q, zeros, feasible, 5);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[0].term, "log_q");
  EXPECT_DOUBLE_EQ(a[0].feasible.mean, 1.5);
  EXPECT_DOUBLE_EQ(a[0].infeasible.mean, 3.5);
  EXPECT_NEAR(a[0].feasible.std_dev, std::sqrt(1.25), 1e-12);
  // Bins of width 1 over [0, 5]: feasible 1,1,1,1,0; infeasible 0,0,1,1,2 → overlap ¼ + ¼.
  EXPECT_EQ(a[0].feasible.histogram, (std::vector<std::size_t>{1, 1, 1, 1, 0}));
  EXPECT_EQ(a[0].infeasible.histogram, (std::vector<std::size_t>{0, 0, 1, 1, 2}));
  EXPECT_DOUBLE_EQ(a[0].overlap, 0.5);
  // Feasible scores lower here. Of the 16 pairs, feasible wins (3, 2) only; ties (2, 2) and
  // (3, 3) count ½ → 2/16.
  EXPECT_DOUBLE_EQ(a[0].auroc, 2.0 / 16.0);
  EXPECT_DOUBLE_EQ(a[2].overlap, 1.0);  // identical (constant) terms overlap fully
  EXPECT_THROW(analysis::likelihood_ablation(log_q, log_q, zeros, std::vector<bool>(8, true)), std::invalid_argument);
}

}  // namespace
}  // namespace feasiflow
