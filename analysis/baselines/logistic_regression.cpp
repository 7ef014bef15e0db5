#include "analysis/baselines/logistic_regression.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

namespace feasiflow::analysis {

namespace {

Eigen::VectorXd sigmoid(const Eigen::VectorXd& z) { return (1.0 + (-z.array()).exp()).inverse().matrix(); }

}  // namespace

LogisticRegression LogisticRegression::fit(const Eigen::MatrixXd& x, const std::vector<bool>& positive, double l2) {
  const Eigen::Index n = x.rows(), d = x.cols();
  if (n != static_cast<Eigen::Index>(positive.size()) || n == 0) throw std::invalid_argument("logistic regression: one label per row");
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) y(i) = positive[static_cast<std::size_t>(i)] ? 1.0 : 0.0;
  if (y.sum() == 0.0 || y.sum() == static_cast<double>(n)) throw std::invalid_argument("logistic regression: both classes are needed");
  LogisticRegression m;
  m.mean_ = x.colwise().mean();
  m.scale_ = ((x.rowwise() - m.mean_).array().square().colwise().mean()).sqrt();
  for (Eigen::Index c = 0; c < d; ++c) {
    if (!(m.scale_(c) > 0)) m.scale_(c) = 1.0;  // a constant column carries nothing
  }
  // Design matrix with a leading column of ones for the intercept.
  Eigen::MatrixXd a(n, d + 1);
  a.col(0).setOnes();
  a.rightCols(d) = ((x.rowwise() - m.mean_).array().rowwise() / m.scale_.array()).matrix();
  Eigen::VectorXd w = Eigen::VectorXd::Zero(d + 1);
  Eigen::MatrixXd penalty = Eigen::MatrixXd::Identity(d + 1, d + 1) * l2;
  penalty(0, 0) = 0.0;  // the intercept is not penalised
  for (int iteration = 0; iteration < 50; ++iteration) {
    const Eigen::VectorXd p = sigmoid(a * w);
    const Eigen::VectorXd gradient = a.transpose() * (p - y) / static_cast<double>(n) + penalty * w;
    const Eigen::VectorXd curvature = (p.array() * (1.0 - p.array())).matrix() / static_cast<double>(n);
    const Eigen::MatrixXd hessian = a.transpose() * curvature.asDiagonal() * a + penalty + 1e-9 * Eigen::MatrixXd::Identity(d + 1, d + 1);
    const Eigen::VectorXd step = hessian.ldlt().solve(gradient);
    w -= step;
    if (step.cwiseAbs().maxCoeff() < 1e-10) break;
  }
  m.intercept_ = w(0);
  m.weights_ = w.tail(d);
  return m;
}

Eigen::VectorXd LogisticRegression::probability(const Eigen::MatrixXd& x) const {
  const Eigen::MatrixXd standardised = ((x.rowwise() - mean_).array().rowwise() / scale_.array()).matrix();
  return sigmoid((standardised * weights_).array() + intercept_);
}

}  // namespace feasiflow::analysis
