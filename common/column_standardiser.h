// ColumnStandardiser: per-column mean and standard deviation of a set of rows, and rows
// standardised by them — the one rule by which feasiflow standardises: the encoder's input
// features, the flow's input, the baselines' inputs, the model domain's embedding distance.
//
// The rule: the mean and the population standard deviation (sum of squared deviations over n),
// computed in two passes. A column whose deviation is at most 1e-12 × max(1, |mean|) has no spread
// to divide by: it gets deviation 1 (its values are shifted by the mean, not scaled) and is marked
// in without_spread. No rows: mean 0 and deviation 1 in every column.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace feasiflow::common {

struct ColumnStandardiser {
  Eigen::RowVectorXd mean, std_dev;   // [d]; std_dev > 0
  std::vector<bool> without_spread;   // [d]: columns given deviation 1 by the rule

  // Fitted on the rows of rows ([n, d]).
  static ColumnStandardiser fit(const Eigen::MatrixXd& rows);
  // Fitted on the rows of every block together (each [n_k, d], one d; no block: d = columns).
  static ColumnStandardiser fit(const std::vector<Eigen::MatrixXd>& blocks, Eigen::Index columns);
  // The rows of x standardised, (x − mean) / std_dev ([n, d]).
  Eigen::MatrixXd apply(const Eigen::MatrixXd& x) const;
};

}  // namespace feasiflow::common
