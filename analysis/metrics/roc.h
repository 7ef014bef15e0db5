// ROC analysis of a binary classifier's scores: the ROC and precision–recall curves and their
// areas, computed exactly.
#pragma once

#include <vector>

namespace feasiflow::analysis {

// Area under the ROC curve: the probability that a random positive scores higher than a random
// negative, ties counting one half (Mann–Whitney U / (n_pos · n_neg)); exact, O(n log n).
// Inputs: scores[i] (higher = more likely positive), positive[i]. Requires at least one positive
// and one negative; throws std::invalid_argument otherwise or on a NaN score.
double auroc(const std::vector<double>& scores, const std::vector<bool>& positive);

struct RocPoint {
  double false_positive_rate;
  double true_positive_rate;
  double threshold;  // classify positive when score ≥ threshold
};

// The ROC curve's vertices from (0, 0) to (1, 1), one per distinct score (ties form one step).
std::vector<RocPoint> roc_curve(const std::vector<double>& scores, const std::vector<bool>& positive);

struct PrecisionRecallPoint {
  double recall;
  double precision;
  double threshold;  // classify positive when score ≥ threshold
};

// The precision–recall curve: one point per distinct score, highest first (ties form one step),
// recall rising to 1. Same inputs and requirements as auroc().
std::vector<PrecisionRecallPoint> precision_recall_curve(const std::vector<double>& scores, const std::vector<bool>& positive);

// Average precision, the area under the precision–recall curve as a step function: Σ over its
// points of (recall gained) × (precision there). Same inputs and requirements as auroc(); 1 for a
// perfect ranking, the positives' share for a random one.
double average_precision(const std::vector<double>& scores, const std::vector<bool>& positive);

}  // namespace feasiflow::analysis
