#include <gtest/gtest.h>

#include <random>

#include "analysis/baselines/one_class_svm.h"
#include "analysis/metrics/roc.h"
#include "analysis/metrics/threshold.h"

namespace feasiflow {
namespace {

// Scores 6 5 4 3 2 1 with labels + + − + − −. ROC vertices (FPR, TPR): (0, ⅓) at 6, (0, ⅔) at 5,
// (⅓, ⅔) at 4, (⅓, 1) at 3, (⅔, 1) at 2, (1, 1) at 1. J = TPR − FPR is largest (⅔) at 3.

TEST(Threshold, YoudenByHand) {
  const std::vector<double> scores{6, 5, 4, 3, 2, 1};
  const std::vector<bool> positive{true, true, false, true, false, false};
  const analysis::ThresholdChoice t = analysis::youden_threshold(scores, positive);
  EXPECT_EQ(t.threshold, 3.0);
  EXPECT_NEAR(t.true_positive_rate, 1.0, 1e-12);
  EXPECT_NEAR(t.false_positive_rate, 1.0 / 3.0, 1e-12);
  // At FPR 0 the best vertex is score 5 (TPR ⅔); allowing ⅓ reaches TPR 1 at 3.
  EXPECT_EQ(analysis::threshold_at_false_positive_rate(scores, positive, 0.05).threshold, 5.0);
  EXPECT_NEAR(analysis::threshold_at_false_positive_rate(scores, positive, 0.05).true_positive_rate, 2.0 / 3.0, 1e-12);
  EXPECT_EQ(analysis::threshold_at_false_positive_rate(scores, positive, 0.34).threshold, 3.0);
}

TEST(Threshold, WhenEverythingIsNegativeAboveTheThresholdIsAboveAllScores) {
  // Reversed scores: no vertex beats J = 0 at (0, 0); δ must classify nothing as positive.
  const analysis::ThresholdChoice t = analysis::youden_threshold({1, 2}, {true, false});
  EXPECT_GT(t.threshold, 2.0);
  EXPECT_TRUE(std::isfinite(t.threshold));
}

}  // namespace
}  // namespace feasiflow
