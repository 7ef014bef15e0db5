#include <gtest/gtest.h>

#include <random>

#include "analysis/metrics/roc.h"

namespace feasiflow {
namespace {

using analysis::auroc;

TEST(Auroc, PerfectReversedAndTied) {
  EXPECT_DOUBLE_EQ(auroc({3, 2, 1, 0}, {true, true, false, false}), 1.0);
  EXPECT_DOUBLE_EQ(auroc({0, 1, 2, 3}, {true, true, false, false}), 0.0);
  EXPECT_DOUBLE_EQ(auroc({5, 5, 5, 5}, {true, false, true, false}), 0.5);
}

// By hand: positives {3, 2, 2}, negatives {2, 1}. Pairs: (3,2) 1, (3,1) 1, (2,2) ½, (2,1) 1,
// (2,2) ½, (2,1) 1 → 5 of 6.
TEST(Auroc, TiesCountOneHalf) {
  EXPECT_NEAR(auroc({3, 2, 2, 2, 1}, {true, true, true, false, false}), 5.0 / 6.0, 1e-15);
}

TEST(Auroc, EqualsTheMannWhitneyCountOnRandomScores) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> value(0, 9);
  std::vector<double> scores;
  std::vector<bool> labels;
  for (int i = 0; i < 300; ++i) {
    scores.push_back(value(rng));
    labels.push_back(rng() % 3 == 0);
  }
  double wins = 0, pairs = 0;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    for (std::size_t j = 0; j < scores.size(); ++j) {
      if (!labels[i] || labels[j]) continue;
      pairs += 1;
      wins += scores[i] > scores[j] ? 1.0 : scores[i] == scores[j] ? 0.5 : 0.0;
    }
  }
  EXPECT_NEAR(auroc(scores, labels), wins / pairs, 1e-12);
}

TEST(Auroc, RejectsOneClassAndNan) {
  EXPECT_THROW(auroc({1, 2}, {true, true}), std::invalid_argument);
  EXPECT_THROW(auroc({1, std::nan("")}, {true, false}), std::invalid_argument);
}

TEST(RocCurve, RunsFromOriginToOneOne) {
  const auto curve = analysis::roc_curve({0.9, 0.8, 0.3, 0.1}, {true, false, true, false});
  ASSERT_EQ(curve.size(), 5u);
  EXPECT_DOUBLE_EQ(curve.front().true_positive_rate, 0.0);
  EXPECT_DOUBLE_EQ(curve.back().false_positive_rate, 1.0);
  EXPECT_DOUBLE_EQ(curve[1].true_positive_rate, 0.5);
  EXPECT_DOUBLE_EQ(curve[1].threshold, 0.9);
}

// Ranked P, N, P, N: precision 1, 1/2, 2/3, 1/2 at recall 1/2, 1/2, 1, 1; a tie group is one
// point; the average precision is the steps' area, 1/2 · 1 + 1/2 · 2/3.
TEST(PrecisionRecallCurve, WorkedRankingWithATie) {
  const auto curve = analysis::precision_recall_curve({0.9, 0.8, 0.7, 0.6}, {true, false, true, false});
  ASSERT_EQ(curve.size(), 4u);
  const double recall[] = {0.5, 0.5, 1.0, 1.0}, precision[] = {1.0, 0.5, 2.0 / 3.0, 0.5};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(curve[i].recall, recall[i]) << i;
    EXPECT_DOUBLE_EQ(curve[i].precision, precision[i]) << i;
  }
  EXPECT_DOUBLE_EQ(curve[2].threshold, 0.7);
  EXPECT_DOUBLE_EQ(analysis::average_precision({0.9, 0.8, 0.7, 0.6}, {true, false, true, false}), 0.5 + 0.5 * 2.0 / 3.0);
  const auto tied = analysis::precision_recall_curve({0.9, 0.5, 0.5, 0.1}, {true, true, false, false});
  ASSERT_EQ(tied.size(), 3u);
  EXPECT_DOUBLE_EQ(tied[1].recall, 1.0);
  EXPECT_DOUBLE_EQ(tied[1].precision, 2.0 / 3.0);
}

}  // namespace
}  // namespace feasiflow
