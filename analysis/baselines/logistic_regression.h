// LogisticRegression: a linear classifier trained with labels, the simplest supervised baseline on
// a handful of design statistics. Inputs are standardised with the training rows' mean and
// deviation; weights by Newton's method (iteratively reweighted least squares) on the mean
// log-loss plus an L2 penalty, which keeps separable data finite.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace feasiflow::analysis {

class LogisticRegression {
 public:
  // x: [n, d] rows, positive[i] their labels (both classes needed); l2: the penalty on the
  // standardised weights. Throws std::invalid_argument on mismatched sizes or a single class.
  static LogisticRegression fit(const Eigen::MatrixXd& x, const std::vector<bool>& positive, double l2 = 1e-3);

  // P(positive) of each row of x ([n]).
  Eigen::VectorXd probability(const Eigen::MatrixXd& x) const;
  // The weights on standardised inputs ([d]) and the intercept.
  const Eigen::VectorXd& weights() const { return weights_; }
  double intercept() const { return intercept_; }

 private:
  Eigen::RowVectorXd mean_, scale_;
  Eigen::VectorXd weights_;
  double intercept_ = 0.0;
};

}  // namespace feasiflow::analysis
