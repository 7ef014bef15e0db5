#include "analysis/baselines/isolation_forest.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

namespace feasiflow::analysis {

namespace {

// c(n): the mean path length of an unsuccessful search among n points.
double average_path(int n) {
  if (n <= 1) return 0.0;
  if (n == 2) return 1.0;
  const double h = std::log(n - 1.0) + 0.5772156649015329;
  return 2.0 * h - 2.0 * (n - 1.0) / n;
}

}  // namespace

IsolationForest IsolationForest::fit(const Eigen::MatrixXd& train, const IsolationForestOptions& options) {
  if (train.rows() < 2 || options.trees < 1 || options.subsample < 2) throw std::invalid_argument("isolation forest: needs two training vectors");
  IsolationForest forest;
  std::mt19937_64 rng(options.seed);
  const int n = static_cast<int>(train.rows()), d = static_cast<int>(train.cols());
  const int psi = std::min(options.subsample, n);
  const int height_limit = static_cast<int>(std::ceil(std::log2(psi)));
  std::vector<int> all(static_cast<std::size_t>(n));
  std::iota(all.begin(), all.end(), 0);
  for (int t = 0; t < options.trees; ++t) {
    std::shuffle(all.begin(), all.end(), rng);
    std::vector<Node> tree;
    // Depth-first: (node index, its points, depth).
    struct Pending {
      int node;
      std::vector<int> points;
      int depth;
    };
    tree.push_back({});
    std::vector<Pending> stack{{0, std::vector<int>(all.begin(), all.begin() + psi), 0}};
    while (!stack.empty()) {
      Pending p = std::move(stack.back());
      stack.pop_back();
      std::vector<int> spread;  // features along which the points differ, and their ranges
      std::vector<std::pair<double, double>> range;
      for (int f = 0; f < d && p.depth < height_limit && p.points.size() > 1; ++f) {
        double lo = train(p.points[0], f), hi = lo;
        for (int i : p.points) lo = std::min(lo, train(i, f)), hi = std::max(hi, train(i, f));
        if (hi > lo) spread.push_back(f), range.emplace_back(lo, hi);
      }
      if (spread.empty()) {
        tree[static_cast<std::size_t>(p.node)].size = static_cast<int>(p.points.size());
        continue;
      }
      const std::size_t chosen = std::uniform_int_distribution<std::size_t>(0, spread.size() - 1)(rng);
      const int f = spread[chosen];
      const double split = std::uniform_real_distribution<double>(range[chosen].first, range[chosen].second)(rng);
      std::vector<int> left, right;
      for (int i : p.points) (train(i, f) < split ? left : right).push_back(i);
      const int l = static_cast<int>(tree.size()), r = l + 1;
      tree.push_back({});
      tree.push_back({});
      Node& node = tree[static_cast<std::size_t>(p.node)];
      node.feature = f;
      node.split = split;
      node.left = l;
      node.right = r;
      stack.push_back({l, std::move(left), p.depth + 1});
      stack.push_back({r, std::move(right), p.depth + 1});
    }
    forest.trees_.push_back(std::move(tree));
  }
  return forest;
}

double IsolationForest::path_length(const std::vector<Node>& tree, const Eigen::RowVectorXd& x) const {
  int node = 0, depth = 0;
  while (tree[static_cast<std::size_t>(node)].feature >= 0) {
    const Node& n = tree[static_cast<std::size_t>(node)];
    node = x(n.feature) < n.split ? n.left : n.right;
    ++depth;
  }
  return depth + average_path(tree[static_cast<std::size_t>(node)].size);
}

Eigen::VectorXd IsolationForest::score(const Eigen::MatrixXd& x) const {
  Eigen::VectorXd out(x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    double sum = 0.0;
    for (const auto& tree : trees_) sum += path_length(tree, x.row(i));
    out(i) = sum / static_cast<double>(trees_.size());
  }
  return out;
}

}  // namespace feasiflow::analysis
