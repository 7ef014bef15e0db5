// The isolation forest baseline (Liu, Ting and Zhou 2008; one-class): random axis-aligned splits
// isolate a point in fewer steps the further it lies from the training set. A design's score is the
// mean path length of its embedding over the trees (higher = more typical), the standard
// ensemble: 100 trees on subsamples of 256, height limit ⌈log₂ 256⌉ = 8, leaf sizes completed by
// c(n), the mean path length of an unsuccessful search in a binary search tree.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace feasiflow::analysis {

struct IsolationForestOptions {
  int trees = 100;
  int subsample = 256;
  std::uint64_t seed = 1;
};

class IsolationForest {
 public:
  // train: [n, d] feasible training vectors (n ≥ 2).
  static IsolationForest fit(const Eigen::MatrixXd& train, const IsolationForestOptions& options = {});
  // Mean path length of each row of x ([n]).
  Eigen::VectorXd score(const Eigen::MatrixXd& x) const;

 private:
  struct Node {
    int feature = -1;         // -1: a leaf
    double split = 0.0;
    int left = -1, right = -1;
    int size = 0;             // training points that reached a leaf
  };
  double path_length(const std::vector<Node>& tree, const Eigen::RowVectorXd& x) const;
  std::vector<std::vector<Node>> trees_;
};

}  // namespace feasiflow::analysis
