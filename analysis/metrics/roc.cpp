#include "analysis/metrics/roc.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace feasiflow::analysis {

namespace {

// Indices sorted by decreasing score; checks the inputs.
std::vector<std::size_t> by_decreasing_score(const std::vector<double>& scores, const std::vector<bool>& positive,
                                             std::size_t& n_pos, std::size_t& n_neg) {
  if (scores.size() != positive.size()) throw std::invalid_argument("scores and labels differ in length");
  n_pos = static_cast<std::size_t>(std::count(positive.begin(), positive.end(), true));
  n_neg = positive.size() - n_pos;
  if (n_pos == 0 || n_neg == 0) throw std::invalid_argument("ROC needs positives and negatives");
  for (double s : scores) {
    if (std::isnan(s)) throw std::invalid_argument("NaN score");
  }
  std::vector<std::size_t> order(scores.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return scores[a] > scores[b]; });
  return order;
}

}  // namespace

std::vector<RocPoint> roc_curve(const std::vector<double>& scores, const std::vector<bool>& positive) {
  std::size_t n_pos = 0, n_neg = 0;
  const std::vector<std::size_t> order = by_decreasing_score(scores, positive, n_pos, n_neg);
  std::vector<RocPoint> curve{{0.0, 0.0, std::numeric_limits<double>::infinity()}};
  std::size_t tp = 0, fp = 0;
  for (std::size_t i = 0; i < order.size();) {
    const double threshold = scores[order[i]];
    for (; i < order.size() && scores[order[i]] == threshold; ++i) (positive[order[i]] ? tp : fp)++;
    curve.push_back({static_cast<double>(fp) / n_neg, static_cast<double>(tp) / n_pos, threshold});
  }
  return curve;
}

double auroc(const std::vector<double>& scores, const std::vector<bool>& positive) {
  // Trapezoids under the curve: a tie group's diagonal step counts its pairs one half.
  const std::vector<RocPoint> curve = roc_curve(scores, positive);
  double area = 0.0;
  for (std::size_t i = 1; i < curve.size(); ++i) {
    area += (curve[i].false_positive_rate - curve[i - 1].false_positive_rate) *
            (curve[i].true_positive_rate + curve[i - 1].true_positive_rate) / 2.0;
  }
  return area;
}

std::vector<PrecisionRecallPoint> precision_recall_curve(const std::vector<double>& scores, const std::vector<bool>& positive) {
  const std::vector<RocPoint> roc = roc_curve(scores, positive);
  const auto n_pos = static_cast<double>(std::count(positive.begin(), positive.end(), true));
  const double n_neg = static_cast<double>(positive.size()) - n_pos;
  std::vector<PrecisionRecallPoint> curve;
  for (std::size_t i = 1; i < roc.size(); ++i) {
    const double tp = roc[i].true_positive_rate * n_pos, fp = roc[i].false_positive_rate * n_neg;
    curve.push_back({roc[i].true_positive_rate, tp / (tp + fp), roc[i].threshold});
  }
  return curve;
}

double average_precision(const std::vector<double>& scores, const std::vector<bool>& positive) {
  double ap = 0.0, recall = 0.0;
  for (const PrecisionRecallPoint& p : precision_recall_curve(scores, positive)) {
    ap += (p.recall - recall) * p.precision;
    recall = p.recall;
  }
  return ap;
}

}  // namespace feasiflow::analysis
