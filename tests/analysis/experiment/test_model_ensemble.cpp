// add_model_ensemble on a hand-built evaluation: two model rows and a baseline row, the ensemble
// inserted between them with its val statistics, its val scores and δ by Youden's J on them.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/experiment/table1_experiment.h"
#include "analysis/metrics/threshold.h"
#include "common/input_error.h"

namespace feasiflow {
namespace {

analysis::Evaluation two_models_and_a_baseline() {
  analysis::Evaluation e;
  e.val_labels = {true, true, false, false};
  e.rows = {{"a", 5, true}, {"b", 5, false}};
  // Model A's val scores {4, 3, 2, 1}: mean 2.5, std √1.25; model B's {10, 40, 20, 30} (B alone
  // ranks val worse than chance), mean 25, std √125.
  e.classifiers.push_back({"A", "nf_gaussian", {4.0, 1.0}, 0.0, {}, {4.0, 3.0, 2.0, 1.0}});
  e.classifiers.push_back({"B", "model_near_miss_ratio", {40.0, 10.0}, 0.0, {}, {10.0, 40.0, 20.0, 30.0}});
  e.classifiers.push_back({"baseline", "oc_svm", {0.0, 1.0}, std::nullopt, {}, {0.0, 1.0, 2.0, 3.0}});
  return e;
}

TEST(ModelEnsemble, IsInsertedAfterTheModelsWithItsValStatisticsAndDelta) {
  analysis::Evaluation e = two_models_and_a_baseline();
  analysis::add_model_ensemble(e, 0, 2);
  ASSERT_EQ(e.classifiers.size(), 4u);
  EXPECT_EQ(e.classifiers[2].column, "model_ensemble");
  EXPECT_EQ(e.classifiers[3].column, "oc_svm");
  const auto& ensemble = e.classifiers[2];
  EXPECT_EQ(ensemble.details["members"], nlohmann::json({"nf_gaussian", "model_near_miss_ratio"}));
  EXPECT_NEAR(ensemble.details["val_mean"][0].get<double>(), 2.5, 1e-12);
  EXPECT_NEAR(ensemble.details["val_std"][1].get<double>(), std::sqrt(125.0), 1e-12);
  const double sa = std::sqrt(1.25), sb = std::sqrt(125.0);
  const std::vector<double> val{0.5 * (1.5 / sa - 15.0 / sb), 0.5 * (0.5 / sa + 15.0 / sb), 0.5 * (-0.5 / sa - 5.0 / sb),
                                0.5 * (-1.5 / sa + 5.0 / sb)};
  ASSERT_EQ(ensemble.val_scores.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(ensemble.val_scores[i], val[i], 1e-12) << i;
  EXPECT_NEAR(ensemble.scores[0], 0.5 * (1.5 / sa + 15.0 / sb), 1e-12);
  EXPECT_NEAR(ensemble.scores[1], 0.5 * (-1.5 / sa - 15.0 / sb), 1e-12);
  ASSERT_TRUE(ensemble.threshold.has_value());
  EXPECT_EQ(*ensemble.threshold, analysis::youden_threshold(val, e.val_labels).threshold);
  EXPECT_NEAR(ensemble.details["val_auroc"].get<double>(), 1.0, 1e-12);
}

// Members need not start at the first row: rows 1 and 2 make an ensemble inserted after row 2.
TEST(ModelEnsemble, OfLaterRowsIsInsertedAfterThem) {
  analysis::Evaluation e = two_models_and_a_baseline();
  analysis::add_model_ensemble(e, 1, 2);
  ASSERT_EQ(e.classifiers.size(), 4u);
  EXPECT_EQ(e.classifiers[0].column, "nf_gaussian");
  EXPECT_EQ(e.classifiers[3].column, "model_ensemble");
  EXPECT_EQ(e.classifiers[3].details["members"], nlohmann::json({"model_near_miss_ratio", "oc_svm"}));
  EXPECT_NEAR(e.classifiers[3].details["val_mean"][1].get<double>(), 1.5, 1e-12);
}

TEST(ModelEnsemble, RefusesOneModelMissingScoresAndAMemberWithoutSpread) {
  analysis::Evaluation e = two_models_and_a_baseline();
  EXPECT_THROW(analysis::add_model_ensemble(e, 0, 1), std::invalid_argument);
  EXPECT_THROW(analysis::add_model_ensemble(e, 0, 4), std::invalid_argument);
  EXPECT_THROW(analysis::add_model_ensemble(e, 2, 2), std::invalid_argument);
  e.classifiers[1].val_scores.clear();
  EXPECT_THROW(analysis::add_model_ensemble(e, 0, 2), std::invalid_argument);
  e = two_models_and_a_baseline();
  e.classifiers[1].val_scores = {7.0, 7.0, 7.0, 7.0};
  try {
    analysis::add_model_ensemble(e, 0, 2);
    ADD_FAILURE() << "a member without spread was accepted";
  } catch (const common::InputError& error) {
    EXPECT_NE(std::string(error.what()).find("model_near_miss_ratio"), std::string::npos) << error.what();
  }
  EXPECT_EQ(e.classifiers.size(), 3u);
}

}  // namespace
}  // namespace feasiflow
