// ScoreEnsemble: several classifiers' scores of the same designs made into one — each standardised
// by its mean and standard deviation over the validation designs (all of them: no label is used),
// then averaged. Models on different GRACE trainings score in different units and offsets, and one
// training's ranking is as much the encoder's as the method's (docs/results/table1.md): the mean of
// standardised scores keeps what the trainings agree on.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace feasiflow::analysis {

class ScoreEnsemble {
 public:
  // val: [n, m] m classifiers' scores of n validation designs (n ≥ 2, m ≥ 1, higher = more
  // feasible). A column's mean and standard deviation are taken over its finite values; a column
  // with fewer than two of them, or without spread, is refused (std::invalid_argument).
  static ScoreEnsemble fit(const Eigen::MatrixXd& val);

  // The mean over the m columns of (s − mean) / std for each row of scores ([n, m] → [n]).
  Eigen::VectorXd score(const Eigen::MatrixXd& scores) const;
  const Eigen::RowVectorXd& mean() const { return mean_; }
  const Eigen::RowVectorXd& std_dev() const { return std_dev_; }

 private:
  Eigen::RowVectorXd mean_, std_dev_;  // [m]
};

}  // namespace feasiflow::analysis
