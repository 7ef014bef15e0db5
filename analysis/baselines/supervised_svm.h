// The labelled ceiling: an RBF support vector classifier trained *with* labels (the validation
// split's feasible and infeasible designs) on standardised embeddings, C = 1 and γ = 1/d
// (scikit-learn's defaults on standardised data). Not a one-class method: Table 1 marks it so.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace feasiflow::analysis {

class SupervisedSvm {
 public:
  SupervisedSvm();
  ~SupervisedSvm();
  SupervisedSvm(SupervisedSvm&&) noexcept;
  SupervisedSvm& operator=(SupervisedSvm&&) noexcept;

  // x: [n, d] with both labels among positive (n ≥ 2).
  static SupervisedSvm fit(const Eigen::MatrixXd& x, const std::vector<bool>& positive);
  // Decision values of the rows of x ([n]): higher = more like the positive class.
  Eigen::VectorXd score(const Eigen::MatrixXd& x) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace feasiflow::analysis
