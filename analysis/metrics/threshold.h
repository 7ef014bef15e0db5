// Choosing a classifier's decision threshold δ on a validation set: classify positive (feasible)
// when score ≥ δ.
#pragma once

#include <vector>

namespace feasiflow::analysis {

struct ThresholdChoice {
  double threshold = 0.0;            // δ
  double true_positive_rate = 0.0;   // on the set it was chosen on
  double false_positive_rate = 0.0;
};

// Youden's J: the ROC vertex maximising TPR − FPR (the first such, i.e. the highest threshold, on
// ties). Same input requirements as auroc().
ThresholdChoice youden_threshold(const std::vector<double>& scores, const std::vector<bool>& positive);

// The ROC vertex with the highest TPR whose FPR does not exceed max_false_positive_rate (e.g. 0.05).
ThresholdChoice threshold_at_false_positive_rate(const std::vector<double>& scores, const std::vector<bool>& positive,
                                                 double max_false_positive_rate);

}  // namespace feasiflow::analysis
