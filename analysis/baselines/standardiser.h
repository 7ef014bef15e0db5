// Standardiser: per-column mean and standard deviation of a training set, so that every baseline on
// embeddings or statistics compares columns in the same units.
#pragma once

#include <Eigen/Core>

namespace feasiflow::analysis {

struct Standardiser {
  Eigen::RowVectorXd mean, inverse_std;  // a column without spread keeps its scale (1)

  // Fitted on the rows of train ([n, d]).
  static Standardiser fit(const Eigen::MatrixXd& train) {
    Standardiser s;
    s.mean = train.colwise().mean();
    const Eigen::RowVectorXd std_dev = ((train.rowwise() - s.mean).array().square().colwise().mean()).sqrt();
    s.inverse_std = std_dev.unaryExpr([](double v) { return v > 1e-12 ? 1.0 / v : 1.0; });
    return s;
  }
  // The rows of x standardised ([n, d]).
  Eigen::MatrixXd apply(const Eigen::MatrixXd& x) const {
    return ((x.rowwise() - mean).array().rowwise() * inverse_std.array()).matrix();
  }
};

}  // namespace feasiflow::analysis
