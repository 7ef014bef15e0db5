#include "analysis/baselines/knn_distance.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/internal/best_on_val.h"

namespace feasiflow::analysis {

KnnDistance KnnDistance::fit(const Eigen::MatrixXd& train, int k) {
  if (train.rows() < 1 || k < 1) throw std::invalid_argument("k-NN distance: needs training vectors and k ≥ 1");
  KnnDistance m;
  m.standardiser_ = common::ColumnStandardiser::fit(train);
  m.train_ = m.standardiser_.apply(train);
  m.k_ = std::min<int>(k, static_cast<int>(train.rows()));
  return m;
}

KnnDistance KnnDistance::fit_on_val(const Eigen::MatrixXd& train, const Eigen::MatrixXd& val, const std::vector<bool>& val_positive,
                                    const std::vector<int>& ks) {
  auto [best, val_auroc] = internal::best_on_val<KnnDistance>(ks, [&](int k) { return fit(train, k); }, val, val_positive);
  best.val_auroc_ = val_auroc;
  return best;
}

Eigen::VectorXd KnnDistance::score(const Eigen::MatrixXd& x) const {
  const Eigen::MatrixXd z = standardiser_.apply(x);
  // Squared distances by ‖a‖² + ‖b‖² − 2a·b, all pairs at once.
  const Eigen::VectorXd zz = z.rowwise().squaredNorm(), tt = train_.rowwise().squaredNorm();
  const Eigen::MatrixXd d2 = ((-2.0 * z * train_.transpose()).colwise() + zz).rowwise() + tt.transpose();
  Eigen::VectorXd out(z.rows());
  std::vector<double> row(static_cast<std::size_t>(d2.cols()));
  for (Eigen::Index i = 0; i < d2.rows(); ++i) {
    for (Eigen::Index j = 0; j < d2.cols(); ++j) row[static_cast<std::size_t>(j)] = std::sqrt(std::max(0.0, d2(i, j)));
    std::nth_element(row.begin(), row.begin() + (k_ - 1), row.end());
    double sum = 0.0;
    for (int j = 0; j < k_; ++j) sum += row[static_cast<std::size_t>(j)];
    out(i) = -sum / k_;
  }
  return out;
}

}  // namespace feasiflow::analysis
