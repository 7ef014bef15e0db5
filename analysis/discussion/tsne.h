// t-SNE (van der Maaten & Hinton 2008) for the paper's Figure 2: 2-D maps of the flow's input
// space (embeddings) and latent space (z = f⁻¹(x)). Exact gradients for small sets, Barnes–Hut
// (van der Maaten 2014: sparse input affinities over 3·perplexity neighbours, a quadtree for the
// repulsion) for thousands of points. Seeded and deterministic. trustworthiness() measures how
// well a map keeps neighbourhoods (Venna & Kaski 2001), as the field checks t-SNE maps.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace feasiflow::analysis {

struct TsneOptions {
  enum class Method { automatic, exact, barnes_hut } method = Method::automatic;  // automatic: exact below 1000 points
  double perplexity = 30.0;            // capped at (n − 1) / 3
  int iterations = 1000;
  double theta = 0.5;                  // Barnes–Hut opening angle
  double early_exaggeration = 12.0;    // for the first exaggeration_iterations
  int exaggeration_iterations = 250;
  double learning_rate = 0.0;          // 0: max(n / early_exaggeration / 4, 50)
  std::uint64_t seed = 1;
};

// x: [n, d] points (n ≥ 2) → [n, 2] map.
Eigen::MatrixXd tsne(const Eigen::MatrixXd& x, const TsneOptions& options = {});

// Trustworthiness of low ([n, 2]) as a map of high ([n, d]) with k neighbours, in [0, 1]:
// 1 − 2/(n k (2n − 3k − 1)) Σ_i Σ_{j ∈ U_k(i)} (r(i, j) − k), U_k(i) the map's k nearest
// neighbours of i that are not among its k nearest in high, r their rank in high. Needs k < n/2.
double trustworthiness(const Eigen::MatrixXd& high, const Eigen::MatrixXd& low, int k);

}  // namespace feasiflow::analysis
