// Cosine-similarity matrices of the paper's Figure 3: samples ordered feasible first, and the mean
// similarity within each class and between them. In the flow's latent space the feasible block
// should be more uniform than in its input space: the flow "normalises" the feasible class.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <vector>

namespace feasiflow::analysis {

struct SimilarityMatrix {
  std::vector<std::size_t> order;  // row i of matrix is sample order[i]: feasible ones first
  std::size_t n_feasible = 0;
  Eigen::MatrixXd matrix;          // [n, n] cos(x_a, x_b), in that order
  double within_feasible = 0.0;    // mean over distinct pairs
  double within_infeasible = 0.0;
  double between = 0.0;
};

// x: [n, d] samples, one label each; zero rows have similarity 0 with everything.
SimilarityMatrix cosine_similarity(const Eigen::MatrixXd& x, const std::vector<bool>& feasible);

nlohmann::json to_json(const SimilarityMatrix& s, bool with_matrix);

}  // namespace feasiflow::analysis
