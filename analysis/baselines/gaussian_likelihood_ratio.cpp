#include "analysis/baselines/gaussian_likelihood_ratio.h"

#include "analysis/baselines/internal/best_on_val.h"

namespace feasiflow::analysis {

GaussianLikelihoodRatio GaussianLikelihoodRatio::fit(const Eigen::MatrixXd& feasible, const Eigen::MatrixXd& background, double shrinkage) {
  GaussianLikelihoodRatio r;
  r.feasible_ = MahalanobisDistance::fit(feasible, shrinkage);
  r.background_ = MahalanobisDistance::fit(background, shrinkage);
  r.shrinkage_ = shrinkage;
  return r;
}

GaussianLikelihoodRatio GaussianLikelihoodRatio::fit_on_val(const Eigen::MatrixXd& feasible, const Eigen::MatrixXd& background,
                                                            const Eigen::MatrixXd& val, const std::vector<bool>& val_positive,
                                                            const std::vector<double>& shrinkages) {
  auto [best, val_auroc] = internal::best_on_val<GaussianLikelihoodRatio>(
      shrinkages, [&](double lambda) { return fit(feasible, background, lambda); }, val, val_positive);
  best.val_auroc_ = val_auroc;
  return best;
}

Eigen::VectorXd GaussianLikelihoodRatio::score(const Eigen::MatrixXd& x) const {
  // MahalanobisDistance's score is −(x − μ)ᵀ Σ⁻¹ (x − μ), twice a Gaussian's log-density up to its normaliser.
  return 0.5 * (feasible_.score(x) - background_.score(x));
}

}  // namespace feasiflow::analysis
