// A one-class likelihood ratio: a design's score is log N_feasible(x) − log N_background(x), two
// Gaussians of embeddings — one fitted on the feasible training designs, one on a background of
// their near-misses (samples::perturbed_designs: one part moved a few mm, no planner label) — each
// with its covariance shrunk towards its mean variance by λ (as MahalanobisDistance). High where a
// design is typical of feasible designs and untypical of near-misses of them. No infeasible design
// and no label enter the fit; λ is chosen on the validation split by AUROC, as the other
// baselines' settings are.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/model/mahalanobis_distance.h"

namespace feasiflow::analysis {

class GaussianLikelihoodRatio {
 public:
  // feasible: [n, d] feasible training embeddings; background: [m, d] their near-misses'
  // (n, m ≥ 2); shrinkage λ ≥ 0.
  static GaussianLikelihoodRatio fit(const Eigen::MatrixXd& feasible, const Eigen::MatrixXd& background, double shrinkage);
  static GaussianLikelihoodRatio fit_on_val(const Eigen::MatrixXd& feasible, const Eigen::MatrixXd& background, const Eigen::MatrixXd& val,
                                            const std::vector<bool>& val_positive, const std::vector<double>& shrinkages = {1e-3, 1e-2, 1e-1, 0.3, 1.0, 3.0, 10.0});

  // log N_feasible(x) − log N_background(x) of each row of x ([n]) up to a constant (the two
  // normalisers'): higher = more like a feasible design.
  Eigen::VectorXd score(const Eigen::MatrixXd& x) const;
  // Its gradient with respect to each row of x ([n, d]): Σ_b⁻¹ (x − μ_b) − Σ_f⁻¹ (x − μ_f).
  Eigen::MatrixXd gradient(const Eigen::MatrixXd& x) const;
  double shrinkage() const { return shrinkage_; }
  Eigen::Index dimension() const { return feasible_.dimension(); }
  double val_auroc() const { return val_auroc_; }

  // {"feasible": Gaussian, "background": Gaussian, "shrinkage", "val_auroc"} (the Gaussians as
  // MahalanobisDistance writes them); from_json refuses a wrong shape (common::InputError).
  nlohmann::json to_json() const;
  static GaussianLikelihoodRatio from_json(const nlohmann::json& j, const std::string& file);

 private:
  MahalanobisDistance feasible_, background_;
  double shrinkage_ = 0.0;
  double val_auroc_ = 0.0;
};

}  // namespace feasiflow::analysis
