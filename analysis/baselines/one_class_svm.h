// The OC-SVM baseline (Schölkopf et al. 1999) on standardised vectors: OpenCV's one-class SVM
// with an RBF kernel, trained on positives (feasible) only; ν and γ chosen on a labelled
// validation set by AUROC. score() is oriented so that higher means more like the training class.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace feasiflow::analysis {

struct OneClassSvmGrid {
  std::vector<double> nu{0.01, 0.05, 0.1, 0.2, 0.5};
  // γ in units of 1/d (d = dimension): γ = factor / d; 1 is scikit-learn's "scale" on standardised data.
  std::vector<double> gamma_factor{0.1, 0.3, 1.0, 3.0};
};

struct OneClassSvmChoice {
  double nu = 0.0, gamma = 0.0, val_auroc = 0.0;
};

class OneClassSvm {
 public:
  OneClassSvm();
  ~OneClassSvm();
  OneClassSvm(OneClassSvm&&) noexcept;
  OneClassSvm& operator=(OneClassSvm&&) noexcept;

  // Fits on the rows of train ([n, d]) with the given ν and γ.
  static OneClassSvm fit(const Eigen::MatrixXd& train, double nu, double gamma);
  // Fits every (ν, γ) of the grid, keeps the one with the best AUROC on (val, val_positive).
  static OneClassSvm fit_on_grid(const Eigen::MatrixXd& train, const Eigen::MatrixXd& val, const std::vector<bool>& val_positive,
                                 const OneClassSvmGrid& grid = {});

  // Decision values of the rows of x ([n]): higher = more like the training set.
  Eigen::VectorXd score(const Eigen::MatrixXd& x) const;
  const OneClassSvmChoice& choice() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace feasiflow::analysis
