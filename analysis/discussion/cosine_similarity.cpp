#include "analysis/discussion/cosine_similarity.h"

#include <stdexcept>

namespace feasiflow::analysis {

SimilarityMatrix cosine_similarity(const Eigen::MatrixXd& x, const std::vector<bool>& feasible) {
  if (static_cast<std::size_t>(x.rows()) != feasible.size()) throw std::invalid_argument("one label per sample expected");
  SimilarityMatrix s;
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t i = 0; i < feasible.size(); ++i) {
      if (feasible[i] == (pass == 0)) s.order.push_back(i);
    }
    if (pass == 0) s.n_feasible = s.order.size();
  }
  const auto n = static_cast<Eigen::Index>(s.order.size());
  Eigen::MatrixXd unit(n, x.cols());
  for (Eigen::Index r = 0; r < n; ++r) {
    const auto row = x.row(static_cast<Eigen::Index>(s.order[static_cast<std::size_t>(r)]));
    const double norm = row.norm();
    unit.row(r) = norm > 0 ? (row / norm).eval() : Eigen::RowVectorXd::Zero(x.cols());
  }
  s.matrix = unit * unit.transpose();
  double sums[3] = {0, 0, 0};
  double counts[3] = {0, 0, 0};
  const auto nf = static_cast<Eigen::Index>(s.n_feasible);
  for (Eigen::Index a = 0; a < n; ++a) {
    for (Eigen::Index b = a + 1; b < n; ++b) {
      const int block = a < nf && b < nf ? 0 : a >= nf && b >= nf ? 1 : 2;
      sums[block] += s.matrix(a, b);
      counts[block] += 1;
    }
  }
  s.within_feasible = counts[0] > 0 ? sums[0] / counts[0] : 0.0;
  s.within_infeasible = counts[1] > 0 ? sums[1] / counts[1] : 0.0;
  s.between = counts[2] > 0 ? sums[2] / counts[2] : 0.0;
  return s;
}

nlohmann::json to_json(const SimilarityMatrix& s, bool with_matrix) {
  nlohmann::json out = {{"n_feasible", s.n_feasible}, {"n", s.order.size()}, {"order", s.order},
                        {"within_feasible", s.within_feasible}, {"within_infeasible", s.within_infeasible}, {"between", s.between}};
  if (with_matrix) {
    nlohmann::json rows = nlohmann::json::array();
    for (Eigen::Index r = 0; r < s.matrix.rows(); ++r) {
      std::vector<double> row(static_cast<std::size_t>(s.matrix.cols()));
      for (Eigen::Index c = 0; c < s.matrix.cols(); ++c) row[static_cast<std::size_t>(c)] = s.matrix(r, c);
      rows.push_back(row);
    }
    out["matrix"] = rows;
  }
  return out;
}

}  // namespace feasiflow::analysis
