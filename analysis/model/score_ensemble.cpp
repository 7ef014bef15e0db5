#include "analysis/baselines/score_ensemble.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/input_error.h"

namespace feasiflow::analysis {

ScoreEnsemble::DegenerateMember::DegenerateMember(Eigen::Index c, const std::string& why)
    : std::invalid_argument("ScoreEnsemble::fit: column " + std::to_string(c) + " " + why), column(c) {}

ScoreEnsemble ScoreEnsemble::fit(const Eigen::MatrixXd& val) {
  if (val.cols() < 1) throw std::invalid_argument("ScoreEnsemble::fit: no classifiers");
  // Standardiser::fit over each column's finite values only: a model may score a design −∞.
  ScoreEnsemble e;
  e.standardiser_.mean.resize(val.cols());
  e.standardiser_.inverse_std.resize(val.cols());
  for (Eigen::Index c = 0; c < val.cols(); ++c) {
    std::vector<double> finite;
    for (Eigen::Index r = 0; r < val.rows(); ++r) {
      if (std::isfinite(val(r, c))) finite.push_back(val(r, c));
    }
    if (finite.size() < 2) throw DegenerateMember(c, "has fewer than two finite scores");
    const Eigen::Map<const Eigen::VectorXd> v(finite.data(), static_cast<Eigen::Index>(finite.size()));
    const double mean = v.mean();
    const double std_dev = std::sqrt((v.array() - mean).square().mean());
    if (!(std_dev > 1e-12 * std::max(1.0, std::abs(mean)))) throw DegenerateMember(c, "has no spread");
    e.standardiser_.mean(c) = mean;
    e.standardiser_.inverse_std(c) = 1.0 / std_dev;
  }
  return e;
}

ScoreEnsemble ScoreEnsemble::fit(const Eigen::MatrixXd& val, const std::vector<std::string>& member_names) {
  if (static_cast<Eigen::Index>(member_names.size()) != val.cols()) throw std::invalid_argument("ScoreEnsemble::fit: one name per column");
  try {
    return fit(val);
  } catch (const DegenerateMember& d) {
    throw common::InputError(member_names[static_cast<std::size_t>(d.column)], "val scores",
                             "no spread over the val designs (fewer than two finite or all alike): no ensemble of it");
  }
}

ScoreEnsemble ScoreEnsemble::from_statistics(const Eigen::RowVectorXd& mean, const Eigen::RowVectorXd& std_dev) {
  if (mean.size() < 1 || mean.size() != std_dev.size() || !mean.allFinite() || !std_dev.allFinite() || (std_dev.array() <= 0.0).any()) {
    throw std::invalid_argument("ScoreEnsemble::from_statistics: one finite mean and positive deviation per member");
  }
  ScoreEnsemble e;
  e.standardiser_.mean = mean;
  e.standardiser_.inverse_std = std_dev.cwiseInverse();
  return e;
}

Eigen::VectorXd ScoreEnsemble::score(const Eigen::MatrixXd& scores) const {
  if (scores.cols() != standardiser_.mean.size()) throw std::invalid_argument("ScoreEnsemble::score: wrong number of columns");
  Eigen::VectorXd out = standardiser_.apply(scores).rowwise().mean();
  for (Eigen::Index r = 0; r < scores.rows(); ++r) {
    if ((scores.row(r).array() == -std::numeric_limits<double>::infinity()).any() || std::isnan(out(r))) {
      out(r) = -std::numeric_limits<double>::infinity();
    }
  }
  return out;
}

}  // namespace feasiflow::analysis
