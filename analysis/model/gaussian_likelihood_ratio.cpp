#include "analysis/model/gaussian_likelihood_ratio.h"

#include "analysis/internal/best_on_val.h"
#include "analysis/internal/json_number.h"
#include "common/input_error.h"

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

Eigen::MatrixXd GaussianLikelihoodRatio::gradient(const Eigen::MatrixXd& x) const {
  return 0.5 * (feasible_.gradient(x) - background_.gradient(x));
}

nlohmann::json GaussianLikelihoodRatio::to_json() const {
  return {{"feasible", feasible_.to_json()}, {"background", background_.to_json()}, {"shrinkage", shrinkage_}, {"val_auroc", val_auroc_}};
}

GaussianLikelihoodRatio GaussianLikelihoodRatio::from_json(const nlohmann::json& j, const std::string& file) {
  if (!j.is_object()) throw common::InputError(file, "", "must be a JSON object");
  GaussianLikelihoodRatio r;
  r.feasible_ = MahalanobisDistance::from_json(j.value("feasible", nlohmann::json()), file, "feasible");
  r.background_ = MahalanobisDistance::from_json(j.value("background", nlohmann::json()), file, "background");
  if (r.background_.dimension() != r.feasible_.dimension()) throw common::InputError(file, "background.mean", "differs in size from feasible.mean");
  r.shrinkage_ = internal::finite_number(j, "shrinkage", file, "");
  r.val_auroc_ = internal::finite_number(j, "val_auroc", file, "");
  return r;
}

}  // namespace feasiflow::analysis
