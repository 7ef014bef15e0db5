#include "analysis/discussion/tsne.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

namespace feasiflow::analysis {

namespace {

Eigen::MatrixXd squared_distances(const Eigen::MatrixXd& x) {
  const Eigen::VectorXd norms = x.rowwise().squaredNorm();
  Eigen::MatrixXd d = (-2.0 * x * x.transpose()).colwise() + norms;
  d.rowwise() += norms.transpose();
  return d.cwiseMax(0.0);
}

// Conditional affinities p_{j|i} over the candidates of row i (their squared distances), with the
// Gaussian's precision found by bisection so that the entropy is log(perplexity).
std::vector<double> conditional_affinities(const std::vector<double>& distances, double perplexity) {
  const double target = std::log(perplexity);
  double beta = 1.0, lo = 0.0, hi = std::numeric_limits<double>::infinity();
  std::vector<double> p(distances.size());
  const double d_min = *std::min_element(distances.begin(), distances.end());
  for (int step = 0; step < 200; ++step) {
    double sum = 0.0, weighted = 0.0;
    for (std::size_t j = 0; j < distances.size(); ++j) {
      p[j] = std::exp(-beta * (distances[j] - d_min));  // shifted for range; cancels in the normalisation
      sum += p[j];
      weighted += p[j] * (distances[j] - d_min);
    }
    const double entropy = std::log(sum) + beta * weighted / sum;
    for (double& v : p) v /= sum;
    if (std::abs(entropy - target) < 1e-5) break;
    if (entropy > target) {
      lo = beta;
      beta = std::isinf(hi) ? beta * 2.0 : (beta + hi) / 2.0;
    } else {
      hi = beta;
      beta = (beta + lo) / 2.0;
    }
  }
  return p;
}

// Symmetric sparse affinities P = (P_{j|i} + P_{i|j}) / 2n as (i, j, p) triples, both directions.
struct SparseAffinities {
  std::vector<std::vector<std::pair<int, double>>> rows;
};

SparseAffinities input_affinities(const Eigen::MatrixXd& x, double perplexity, int neighbours) {
  const int n = static_cast<int>(x.rows());
  const Eigen::MatrixXd d = squared_distances(x);
  std::vector<std::vector<std::pair<int, double>>> conditional(n);
  for (int i = 0; i < n; ++i) {
    std::vector<int> order;
    for (int j = 0; j < n; ++j) {
      if (j != i) order.push_back(j);
    }
    if (neighbours < n - 1) {
      std::partial_sort(order.begin(), order.begin() + neighbours, order.end(),
                        [&](int a, int b) { return d(i, a) < d(i, b) || (d(i, a) == d(i, b) && a < b); });
      order.resize(static_cast<std::size_t>(neighbours));
    }
    std::vector<double> distances;
    for (int j : order) distances.push_back(d(i, j));
    const std::vector<double> p = conditional_affinities(distances, perplexity);
    for (std::size_t k = 0; k < order.size(); ++k) conditional[i].push_back({order[k], p[k]});
  }
  // Symmetrise: accumulate p_{j|i} into (i, j) and (j, i).
  std::vector<std::vector<std::pair<int, double>>> sym(n);
  for (int i = 0; i < n; ++i) {
    for (const auto& [j, p] : conditional[i]) {
      sym[i].push_back({j, p});
      sym[j].push_back({i, p});
    }
  }
  SparseAffinities out;
  out.rows.resize(n);
  for (int i = 0; i < n; ++i) {
    std::sort(sym[i].begin(), sym[i].end());
    for (const auto& [j, p] : sym[i]) {
      if (!out.rows[i].empty() && out.rows[i].back().first == j) {
        out.rows[i].back().second += p / (2.0 * n);
      } else {
        out.rows[i].push_back({j, p / (2.0 * n)});
      }
    }
  }
  return out;
}

// A quadtree over the map's points holding each cell's point count and centre of mass.
class QuadTree {
 public:
  explicit QuadTree(const Eigen::MatrixXd& y) : y_(y) {
    const Eigen::Vector2d lo = y.colwise().minCoeff(), hi = y.colwise().maxCoeff();
    const Eigen::Vector2d centre = (lo + hi) / 2.0;
    const double half = std::max((hi - lo).maxCoeff() / 2.0, 1e-9) * 1.0001;
    nodes_.push_back(Node{centre, half});
    for (int i = 0; i < y.rows(); ++i) insert(0, i, 0);
  }

  // Σ_j w_ij² (y_i − y_j) and Σ_j w_ij over all j ≠ i, cells far enough summarised (w = 1/(1 + d²)).
  void repulsion(int i, double theta, Eigen::Vector2d& force, double& z) const { visit(0, i, theta, force, z); }

 private:
  struct Node {
    Eigen::Vector2d centre;
    double half;
    Eigen::Vector2d mass_centre = Eigen::Vector2d::Zero();
    int count = 0;
    int point = -1;      // the single point of a leaf
    int children = -1;   // index of the first of four children
  };

  void insert(int node, int i, int depth) {
    Node& n = nodes_[node];
    const Eigen::Vector2d p = y_.row(i).transpose();
    n.mass_centre = (n.mass_centre * n.count + p) / (n.count + 1);
    ++n.count;
    if (n.count == 1 && n.children < 0) {
      n.point = i;
      return;
    }
    if (depth > 40) return;  // coincident points: keep them summarised in this cell
    if (n.children < 0) {
      const int first = static_cast<int>(nodes_.size());
      const Eigen::Vector2d c = n.centre;
      const double h = n.half / 2.0;
      for (int q = 0; q < 4; ++q) {
        nodes_.push_back(Node{c + Eigen::Vector2d((q & 1) ? h : -h, (q & 2) ? h : -h), h});
      }
      nodes_[node].children = first;
      const int old = nodes_[node].point;
      nodes_[node].point = -1;
      if (old >= 0) insert(child_of(node, old), old, depth + 1);
    }
    insert(child_of(node, i), i, depth + 1);
  }

  int child_of(int node, int i) const {
    const Node& n = nodes_[node];
    return n.children + (y_(i, 0) > n.centre.x() ? 1 : 0) + (y_(i, 1) > n.centre.y() ? 2 : 0);
  }

  void visit(int node, int i, double theta, Eigen::Vector2d& force, double& z) const {
    const Node& n = nodes_[node];
    if (n.count == 0) return;
    const Eigen::Vector2d diff = y_.row(i).transpose() - n.mass_centre;
    const double d2 = diff.squaredNorm();
    const bool leaf = n.children < 0;
    if (leaf && n.count == 1 && n.point == i) return;
    if (leaf || 2.0 * n.half < theta * std::sqrt(d2)) {
      // Summarised; a leaf holding i among coincident points counts the others only.
      const int count = leaf && n.point < 0 && d2 == 0.0 ? n.count - 1 : n.count;
      const double w = 1.0 / (1.0 + d2);
      z += count * w;
      force += count * w * w * diff;
      return;
    }
    for (int q = 0; q < 4; ++q) visit(n.children + q, i, theta, force, z);
  }

  const Eigen::MatrixXd& y_;
  std::vector<Node> nodes_;
};

}  // namespace

Eigen::MatrixXd tsne(const Eigen::MatrixXd& x, const TsneOptions& options) {
  const int n = static_cast<int>(x.rows());
  if (n < 2) throw std::invalid_argument("t-SNE needs at least two points");
  if (!x.allFinite()) throw std::invalid_argument("t-SNE: non-finite input");
  const bool exact = options.method == TsneOptions::Method::exact ||
                     (options.method == TsneOptions::Method::automatic && n < 1000);
  const double perplexity = std::max(1.0, std::min(options.perplexity, (n - 1) / 3.0));
  const int neighbours = exact ? n - 1 : std::min(n - 1, static_cast<int>(3.0 * perplexity));
  const SparseAffinities p = input_affinities(x, perplexity, neighbours);
  const double learning_rate = options.learning_rate > 0 ? options.learning_rate : std::max(n / options.early_exaggeration / 4.0, 50.0);

  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal(0.0, 1e-4);
  Eigen::MatrixXd y(n, 2), velocity = Eigen::MatrixXd::Zero(n, 2), gains = Eigen::MatrixXd::Ones(n, 2), gradient(n, 2);
  for (int i = 0; i < n; ++i) y(i, 0) = normal(rng), y(i, 1) = normal(rng);

  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    const bool exaggerated = iteration < options.exaggeration_iterations;
    const double exaggeration = exaggerated ? options.early_exaggeration : 1.0;
    const double momentum = exaggerated ? 0.5 : 0.8;
    // Attraction over the sparse P; repulsion exactly or through the quadtree.
    Eigen::MatrixXd attraction = Eigen::MatrixXd::Zero(n, 2), repulsion = Eigen::MatrixXd::Zero(n, 2);
    for (int i = 0; i < n; ++i) {
      for (const auto& [j, pij] : p.rows[i]) {
        const Eigen::RowVector2d diff = y.row(i) - y.row(j);
        attraction.row(i) += exaggeration * pij / (1.0 + diff.squaredNorm()) * diff;
      }
    }
    double z = 0.0;
    if (exact) {
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          if (j == i) continue;
          const Eigen::RowVector2d diff = y.row(i) - y.row(j);
          const double w = 1.0 / (1.0 + diff.squaredNorm());
          z += w;
          repulsion.row(i) += w * w * diff;
        }
      }
    } else {
      const QuadTree tree(y);
      for (int i = 0; i < n; ++i) {
        Eigen::Vector2d force = Eigen::Vector2d::Zero();
        tree.repulsion(i, options.theta, force, z);
        repulsion.row(i) = force.transpose();
      }
    }
    gradient = 4.0 * (attraction - repulsion / z);
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < 2; ++c) {
        gains(i, c) = (gradient(i, c) > 0) != (velocity(i, c) > 0) ? gains(i, c) + 0.2 : std::max(gains(i, c) * 0.8, 0.01);
        velocity(i, c) = momentum * velocity(i, c) - learning_rate * gains(i, c) * gradient(i, c);
      }
    }
    y += velocity;
    y.rowwise() -= y.colwise().mean();
  }
  return y;
}

double trustworthiness(const Eigen::MatrixXd& high, const Eigen::MatrixXd& low, int k) {
  const int n = static_cast<int>(high.rows());
  if (low.rows() != n) throw std::invalid_argument("trustworthiness: the map has another number of points");
  if (k < 1 || 2 * k >= n) throw std::invalid_argument("trustworthiness: needs 1 ≤ k < n/2");
  const Eigen::MatrixXd dh = squared_distances(high), dl = squared_distances(low);
  double penalty = 0.0;
  std::vector<int> order(static_cast<std::size_t>(n)), rank(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      if (a == i || b == i) return a == i && b != i;  // i itself first (rank 0)
      return dh(i, a) < dh(i, b) || (dh(i, a) == dh(i, b) && a < b);
    });
    for (int r = 0; r < n; ++r) rank[static_cast<std::size_t>(order[static_cast<std::size_t>(r)])] = r;
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + k + 1, order.end(), [&](int a, int b) {
      if (a == i || b == i) return a == i && b != i;
      return dl(i, a) < dl(i, b) || (dl(i, a) == dl(i, b) && a < b);
    });
    for (int m = 1; m <= k; ++m) {
      const int r = rank[static_cast<std::size_t>(order[static_cast<std::size_t>(m)])];
      if (r > k) penalty += r - k;
    }
  }
  return 1.0 - 2.0 / (n * k * (2.0 * n - 3.0 * k - 1.0)) * penalty;
}

}  // namespace feasiflow::analysis
