#include "analysis/baselines/mahalanobis_distance.h"

#include <Eigen/Cholesky>
#include <stdexcept>

#include "analysis/baselines/internal/best_on_val.h"

namespace feasiflow::analysis {

MahalanobisDistance MahalanobisDistance::fit(const Eigen::MatrixXd& train, double shrinkage) {
  if (train.rows() < 2 || !(shrinkage >= 0.0)) throw std::invalid_argument("Mahalanobis distance: needs two training vectors and λ ≥ 0");
  MahalanobisDistance m;
  m.mean_ = train.colwise().mean();
  const Eigen::MatrixXd centred = train.rowwise() - m.mean_;
  Eigen::MatrixXd covariance = centred.transpose() * centred / static_cast<double>(train.rows() - 1);
  const auto d = covariance.rows();
  const double scale = covariance.trace() / static_cast<double>(d);
  covariance.diagonal().array() += shrinkage * (scale > 0.0 ? scale : 1.0) + 1e-12;
  m.precision_ = covariance.ldlt().solve(Eigen::MatrixXd::Identity(d, d));
  m.shrinkage_ = shrinkage;
  return m;
}

MahalanobisDistance MahalanobisDistance::fit_on_val(const Eigen::MatrixXd& train, const Eigen::MatrixXd& val,
                                                    const std::vector<bool>& val_positive, const std::vector<double>& shrinkages) {
  auto [best, val_auroc] =
      internal::best_on_val<MahalanobisDistance>(shrinkages, [&](double lambda) { return fit(train, lambda); }, val, val_positive);
  best.val_auroc_ = val_auroc;
  return best;
}

Eigen::VectorXd MahalanobisDistance::score(const Eigen::MatrixXd& x) const {
  const Eigen::MatrixXd centred = x.rowwise() - mean_;
  return -((centred * precision_).array() * centred.array()).rowwise().sum().matrix();
}

}  // namespace feasiflow::analysis
