// Model selection of the one-class scores (the baselines, the near-miss ratio's shrinkage): each
// parameter fitted, the one whose scores rank the validation split best (AUROC) kept.
#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "analysis/metrics/roc.h"

namespace feasiflow::analysis::internal {

// fit(parameter) → Model with score(x) → Eigen::VectorXd. Returns the best model and its val AUROC.
template <class Model, class Parameter, class Fit>
std::pair<Model, double> best_on_val(const std::vector<Parameter>& parameters, Fit fit, const Eigen::MatrixXd& val,
                                     const std::vector<bool>& val_positive) {
  std::pair<Model, double> best{Model(), -1.0};
  for (const Parameter& parameter : parameters) {
    Model candidate = fit(parameter);
    const Eigen::VectorXd s = candidate.score(val);
    const double a = auroc(std::vector<double>(s.data(), s.data() + s.size()), val_positive);
    if (a > best.second) best = {std::move(candidate), a};
  }
  return best;
}

}  // namespace feasiflow::analysis::internal
