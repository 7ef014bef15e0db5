// ScoreEnsemble: several classifiers' scores of the same designs made into one — each standardised
// by its mean and standard deviation over the validation designs (feasible and infeasible alike: no
// label is used), then averaged. Models on different GRACE trainings score in different units and
// offsets, and one training's ranking is as much the encoder's as the method's
// (docs/results/table1.md): the mean of standardised scores keeps what the trainings agree on.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/column_standardiser.h"

namespace feasiflow::analysis {

class ScoreEnsemble {
 public:
  // A member fit refuses: its column of val and why.
  struct DegenerateMember : std::invalid_argument {
    DegenerateMember(Eigen::Index column, const std::string& why);
    Eigen::Index column;
  };

  // val: [n, m] m classifiers' scores of n validation designs (m ≥ 1; higher = more feasible). A
  // column's mean and standard deviation are taken over its finite values; a column with fewer than
  // two of them, or with a spread below 1e-12 of its magnitude, is refused (DegenerateMember).
  static ScoreEnsemble fit(const Eigen::MatrixXd& val);
  // The same with each column named (member_names: one per column): a refused column is bad input,
  // common::InputError naming its member.
  static ScoreEnsemble fit(const Eigen::MatrixXd& val, const std::vector<std::string>& member_names);
  // From the members' val means and standard deviations ([m] each, every deviation > 0; as a saved
  // model keeps them). std::invalid_argument otherwise.
  static ScoreEnsemble from_statistics(const Eigen::RowVectorXd& mean, const Eigen::RowVectorXd& std_dev);

  // scores: [k, m] the same m classifiers' scores of any k designs → [k], the mean over the columns
  // of (s − mean) / std. A design that any member scores −∞ or NaN gets −∞ (ranks lowest).
  Eigen::VectorXd score(const Eigen::MatrixXd& scores) const;
  // The val statistics of each member ([m]), as fitted.
  Eigen::RowVectorXd mean() const { return standardiser_.mean; }
  Eigen::RowVectorXd std_dev() const { return standardiser_.std_dev; }

 private:
  common::ColumnStandardiser standardiser_;
};

}  // namespace feasiflow::analysis
