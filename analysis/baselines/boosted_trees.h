// BoostedTrees: gradient-boosted regression trees on the log-loss (Friedman 2001), a small
// non-linear supervised baseline on design statistics — it finds thresholds and interactions a
// linear model cannot. Each tree is grown greedily to a fixed depth on the gradient of the loss,
// its leaves set by one Newton step; the ensemble's sum is the log-odds of the positive class.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace feasiflow::analysis {

struct BoostedTreesOptions {
  int trees = 100;
  int depth = 3;
  double learning_rate = 0.1;
  int min_leaf = 10;      // rows a leaf holds at least
  double l2 = 1.0;        // on the leaf values (Newton step denominator)
};

class BoostedTrees {
 public:
  // x: [n, d] rows, positive[i] their labels (both classes needed). Deterministic.
  static BoostedTrees fit(const Eigen::MatrixXd& x, const std::vector<bool>& positive, const BoostedTreesOptions& options = {});

  // Log-odds of the positive class for each row of x ([n]); higher = more likely positive.
  Eigen::VectorXd log_odds(const Eigen::MatrixXd& x) const;

 private:
  struct Node {
    int feature = -1;        // -1: a leaf
    double threshold = 0.0;  // go left when x[feature] ≤ threshold
    int left = -1, right = -1;
    double value = 0.0;      // leaves
  };
  std::vector<std::vector<Node>> trees_;
  double base_ = 0.0;
  double learning_rate_ = 0.1;
};

}  // namespace feasiflow::analysis
