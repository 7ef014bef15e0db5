// The k-nearest-neighbour baseline (one-class): a design's score is minus the mean Euclidean
// distance of its standardised embedding to its k nearest feasible training embeddings; k chosen
// on the validation split by AUROC, as OC-SVM's ν and γ are.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "common/column_standardiser.h"

namespace feasiflow::analysis {

class KnnDistance {
 public:
  // train: [n, d] feasible training vectors (n ≥ 1); k ≥ 1 (clamped to n).
  static KnnDistance fit(const Eigen::MatrixXd& train, int k);
  // Each k of ks fitted, the one with the best AUROC on (val, val_positive) kept.
  static KnnDistance fit_on_val(const Eigen::MatrixXd& train, const Eigen::MatrixXd& val, const std::vector<bool>& val_positive,
                                const std::vector<int>& ks = {1, 5, 10, 20});

  // Scores of the rows of x ([n]): higher = nearer the training set.
  Eigen::VectorXd score(const Eigen::MatrixXd& x) const;
  int k() const { return k_; }
  double val_auroc() const { return val_auroc_; }

 private:
  common::ColumnStandardiser standardiser_;
  Eigen::MatrixXd train_;  // standardised
  int k_ = 1;
  double val_auroc_ = 0.0;
};

}  // namespace feasiflow::analysis
