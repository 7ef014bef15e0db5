// The Mahalanobis baseline (one-class): a design's score is minus the squared Mahalanobis distance of
// its embedding to the feasible training embeddings' mean, under their covariance shrunk towards
// its mean variance (Σ + λ·tr(Σ)/d·I, λ chosen on the validation split by AUROC): 94 values from a
// few thousand designs need the shrinkage to be invertible and stable. The same shrunk Gaussian is
// each half of the model's near-miss ratio (GaussianLikelihoodRatio): it lives with the model.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace feasiflow::analysis {

class MahalanobisDistance {
 public:
  // train: [n, d] feasible training vectors (n ≥ 2); shrinkage λ ≥ 0.
  static MahalanobisDistance fit(const Eigen::MatrixXd& train, double shrinkage);
  static MahalanobisDistance fit_on_val(const Eigen::MatrixXd& train, const Eigen::MatrixXd& val, const std::vector<bool>& val_positive,
                                        const std::vector<double>& shrinkages = {1e-3, 1e-2, 1e-1, 1.0});

  // −(x − μ)ᵀ Σ⁻¹ (x − μ) of each row of x ([n]): higher = more typical.
  Eigen::VectorXd score(const Eigen::MatrixXd& x) const;
  // Its gradient with respect to each row of x: −2 Σ⁻¹ (x − μ) ([n, d]).
  Eigen::MatrixXd gradient(const Eigen::MatrixXd& x) const;
  double shrinkage() const { return shrinkage_; }
  Eigen::Index dimension() const { return mean_.size(); }

  // {"mean": [d], "precision": [d][d], "shrinkage", "val_auroc"}; from_json refuses a wrong shape or
  // a value that is not finite (common::InputError naming file and field).
  nlohmann::json to_json() const;
  static MahalanobisDistance from_json(const nlohmann::json& j, const std::string& file, const std::string& field);
  double val_auroc() const { return val_auroc_; }

 private:
  Eigen::RowVectorXd mean_;
  Eigen::MatrixXd precision_;  // the inverse of the shrunk covariance
  double shrinkage_ = 0.0;
  double val_auroc_ = 0.0;
};

}  // namespace feasiflow::analysis
