#include "analysis/baselines/boosted_trees.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace feasiflow::analysis {

BoostedTrees BoostedTrees::fit(const Eigen::MatrixXd& x, const std::vector<bool>& positive, const BoostedTreesOptions& options) {
  const Eigen::Index n = x.rows(), d = x.cols();
  if (n != static_cast<Eigen::Index>(positive.size()) || n == 0) throw std::invalid_argument("boosted trees: one label per row");
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) y(i) = positive[static_cast<std::size_t>(i)] ? 1.0 : 0.0;
  const double rate = y.mean();
  if (rate == 0.0 || rate == 1.0) throw std::invalid_argument("boosted trees: both classes are needed");
  BoostedTrees model;
  model.base_ = std::log(rate / (1.0 - rate));
  model.learning_rate_ = options.learning_rate;
  Eigen::VectorXd f = Eigen::VectorXd::Constant(n, model.base_);
  // Rows sorted by each feature once; a node's rows keep that order when filtered.
  std::vector<std::vector<int>> sorted(static_cast<std::size_t>(d));
  for (Eigen::Index c = 0; c < d; ++c) {
    auto& order = sorted[static_cast<std::size_t>(c)];
    order.resize(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return x(a, c) < x(b, c); });
  }
  for (int t = 0; t < options.trees; ++t) {
    const Eigen::VectorXd p = (1.0 + (-f.array()).exp()).inverse().matrix();
    const Eigen::VectorXd g = p - y;                                   // ∂loss/∂f
    const Eigen::VectorXd h = (p.array() * (1.0 - p.array())).matrix();  // ∂²loss/∂f²
    std::vector<Node> tree;
    std::vector<int> node_of(static_cast<std::size_t>(n), 0);
    tree.push_back({});
    std::vector<int> frontier{0};
    for (int level = 0; level <= options.depth; ++level) {
      std::vector<int> next;
      for (int id : frontier) {
        double G = 0.0, H = 0.0;
        int count = 0;
        for (Eigen::Index i = 0; i < n; ++i) {
          if (node_of[static_cast<std::size_t>(i)] == id) G += g(i), H += h(i), ++count;
        }
        tree[static_cast<std::size_t>(id)].value = -G / (H + options.l2);
        if (level == options.depth || count < 2 * options.min_leaf) continue;
        // The split of largest gain in G²/(H + λ) over every feature and threshold.
        double best_gain = 1e-12, best_threshold = 0.0;
        int best_feature = -1;
        for (Eigen::Index c = 0; c < d; ++c) {
          double gl = 0.0, hl = 0.0;
          int left = 0;
          const auto& order = sorted[static_cast<std::size_t>(c)];
          for (std::size_t k = 0; k < order.size(); ++k) {
            const int i = order[k];
            if (node_of[static_cast<std::size_t>(i)] != id) continue;
            gl += g(i), hl += h(i), ++left;
            // The next row of this node along feature c: a split needs a change of value there.
            std::size_t m = k + 1;
            while (m < order.size() && node_of[static_cast<std::size_t>(order[m])] != id) ++m;
            if (m == order.size() || x(order[m], c) <= x(i, c)) continue;
            if (left < options.min_leaf || count - left < options.min_leaf) continue;
            const double gr = G - gl, hr = H - hl;
            const double gain = gl * gl / (hl + options.l2) + gr * gr / (hr + options.l2) - G * G / (H + options.l2);
            if (gain > best_gain) {
              best_gain = gain;
              best_feature = static_cast<int>(c);
              best_threshold = 0.5 * (x(i, c) + x(order[m], c));
            }
          }
        }
        if (best_feature < 0) continue;
        const int left_id = static_cast<int>(tree.size()), right_id = left_id + 1;
        tree.push_back({});
        tree.push_back({});
        Node& node = tree[static_cast<std::size_t>(id)];
        node.feature = best_feature;
        node.threshold = best_threshold;
        node.left = left_id;
        node.right = right_id;
        for (Eigen::Index i = 0; i < n; ++i) {
          if (node_of[static_cast<std::size_t>(i)] == id) node_of[static_cast<std::size_t>(i)] = x(i, best_feature) <= best_threshold ? left_id : right_id;
        }
        next.push_back(left_id);
        next.push_back(right_id);
      }
      frontier = next;
    }
    for (Eigen::Index i = 0; i < n; ++i) f(i) += options.learning_rate * tree[static_cast<std::size_t>(node_of[static_cast<std::size_t>(i)])].value;
    model.trees_.push_back(std::move(tree));
  }
  return model;
}

Eigen::VectorXd BoostedTrees::log_odds(const Eigen::MatrixXd& x) const {
  Eigen::VectorXd out = Eigen::VectorXd::Constant(x.rows(), base_);
  for (const auto& tree : trees_) {
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      int id = 0;
      while (tree[static_cast<std::size_t>(id)].feature >= 0) {
        const Node& node = tree[static_cast<std::size_t>(id)];
        id = x(i, node.feature) <= node.threshold ? node.left : node.right;
      }
      out(i) += learning_rate_ * tree[static_cast<std::size_t>(id)].value;
    }
  }
  return out;
}

}  // namespace feasiflow::analysis
