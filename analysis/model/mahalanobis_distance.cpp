#include "analysis/model/mahalanobis_distance.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "analysis/internal/best_on_val.h"
#include "analysis/internal/json_number.h"
#include "common/input_error.h"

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
  const Eigen::MatrixXd precision = covariance.ldlt().solve(Eigen::MatrixXd::Identity(d, d));
  m.precision_ = 0.5 * (precision + precision.transpose());  // symmetric to the last bit, as gradient() and from_json expect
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

Eigen::MatrixXd MahalanobisDistance::gradient(const Eigen::MatrixXd& x) const {
  // The precision matrix is symmetric, so d/dx of −cᵀPc is −2Pc, row by row −2 c P.
  return -2.0 * (x.rowwise() - mean_) * precision_;
}

nlohmann::json MahalanobisDistance::to_json() const {
  nlohmann::json precision = nlohmann::json::array();
  for (Eigen::Index r = 0; r < precision_.rows(); ++r) {
    const Eigen::RowVectorXd row = precision_.row(r);  // a copy: the rows of a column-major matrix are strided
    precision.push_back(std::vector<double>(row.data(), row.data() + row.size()));
  }
  return {{"mean", std::vector<double>(mean_.data(), mean_.data() + mean_.size())}, {"precision", precision},
          {"shrinkage", shrinkage_}, {"val_auroc", val_auroc_}};
}

namespace {

std::vector<double> finite_numbers(const nlohmann::json& j, std::size_t count, const std::string& file, const std::string& field) {
  if (!j.is_array() || j.size() != count) throw common::InputError(file, field, "must be an array of " + std::to_string(count) + " numbers");
  std::vector<double> out;
  for (const auto& v : j) {
    if (!v.is_number() || !std::isfinite(v.get<double>())) throw common::InputError(file, field, "must hold finite numbers only");
    out.push_back(v.get<double>());
  }
  return out;
}

}  // namespace

MahalanobisDistance MahalanobisDistance::from_json(const nlohmann::json& j, const std::string& file, const std::string& field) {
  if (!j.is_object() || !j.contains("mean") || !j["mean"].is_array() || j["mean"].empty()) {
    throw common::InputError(file, field + ".mean", "missing or not an array of numbers");
  }
  MahalanobisDistance m;
  const std::size_t d = j["mean"].size();
  const std::vector<double> mean = finite_numbers(j["mean"], d, file, field + ".mean");
  m.mean_ = Eigen::Map<const Eigen::RowVectorXd>(mean.data(), static_cast<Eigen::Index>(d));
  const nlohmann::json& precision = j.contains("precision") ? j["precision"] : nlohmann::json();
  if (!precision.is_array() || precision.size() != d) throw common::InputError(file, field + ".precision", "must be a " + std::to_string(d) + " × " + std::to_string(d) + " matrix");
  m.precision_.resize(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(d));
  for (std::size_t r = 0; r < d; ++r) {
    const std::vector<double> row = finite_numbers(precision[r], d, file, field + ".precision[" + std::to_string(r) + "]");
    m.precision_.row(static_cast<Eigen::Index>(r)) = Eigen::Map<const Eigen::RowVectorXd>(row.data(), static_cast<Eigen::Index>(d));
  }
  // gradient() relies on a symmetric precision matrix (the inverse of a covariance).
  if (!m.precision_.isApprox(m.precision_.transpose(), 1e-9)) throw common::InputError(file, field + ".precision", "must be symmetric");
  m.shrinkage_ = internal::finite_number(j, "shrinkage", file, field);
  m.val_auroc_ = internal::finite_number(j, "val_auroc", file, field);
  return m;
}

}  // namespace feasiflow::analysis
