#include "analysis/model/score_ensemble.h"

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
  // common::ColumnStandardiser's rule over each column's finite values only (a model may score a
  // design −∞); a column it gives no spread is refused, not scaled by 1.
  ScoreEnsemble e;
  e.standardiser_.mean.resize(val.cols());
  e.standardiser_.std_dev.resize(val.cols());
  e.standardiser_.without_spread.assign(static_cast<std::size_t>(val.cols()), false);
  for (Eigen::Index c = 0; c < val.cols(); ++c) {
    std::vector<double> finite;
    for (Eigen::Index r = 0; r < val.rows(); ++r) {
      if (std::isfinite(val(r, c))) finite.push_back(val(r, c));
    }
    if (finite.size() < 2) throw DegenerateMember(c, "has fewer than two finite scores");
    const common::ColumnStandardiser column =
        common::ColumnStandardiser::fit(Eigen::Map<const Eigen::VectorXd>(finite.data(), static_cast<Eigen::Index>(finite.size())));
    if (column.without_spread[0]) throw DegenerateMember(c, "has no spread");
    e.standardiser_.mean(c) = column.mean(0);
    e.standardiser_.std_dev(c) = column.std_dev(0);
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
  e.standardiser_.std_dev = std_dev;
  e.standardiser_.without_spread.assign(static_cast<std::size_t>(mean.size()), false);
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
