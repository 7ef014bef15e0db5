#include "analysis/baselines/score_ensemble.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace feasiflow::analysis {

ScoreEnsemble ScoreEnsemble::fit(const Eigen::MatrixXd& val) {
  if (val.cols() < 1) throw std::invalid_argument("ScoreEnsemble::fit: no classifiers");
  ScoreEnsemble e;
  e.mean_.resize(val.cols());
  e.std_dev_.resize(val.cols());
  for (Eigen::Index c = 0; c < val.cols(); ++c) {
    double sum = 0.0;
    Eigen::Index finite = 0;
    for (Eigen::Index r = 0; r < val.rows(); ++r) {
      if (std::isfinite(val(r, c))) sum += val(r, c), ++finite;
    }
    if (finite < 2) throw std::invalid_argument("ScoreEnsemble::fit: column " + std::to_string(c) + " has fewer than two finite scores");
    const double mean = sum / static_cast<double>(finite);
    double squares = 0.0;
    for (Eigen::Index r = 0; r < val.rows(); ++r) {
      if (std::isfinite(val(r, c))) squares += (val(r, c) - mean) * (val(r, c) - mean);
    }
    const double std_dev = std::sqrt(squares / static_cast<double>(finite));
    if (!(std_dev > 0.0)) throw std::invalid_argument("ScoreEnsemble::fit: column " + std::to_string(c) + " has no spread");
    e.mean_(c) = mean;
    e.std_dev_(c) = std_dev;
  }
  return e;
}

Eigen::VectorXd ScoreEnsemble::score(const Eigen::MatrixXd& scores) const {
  if (scores.cols() != mean_.size()) throw std::invalid_argument("ScoreEnsemble::score: wrong number of columns");
  return ((scores.rowwise() - mean_).array().rowwise() / std_dev_.array()).rowwise().mean().matrix();
}

}  // namespace feasiflow::analysis
