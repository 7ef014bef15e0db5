#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "analysis/metrics/evaluation.h"
#include "analysis/metrics/roc.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

analysis::Evaluation hand_evaluation() {
  analysis::Evaluation e;
  e.rows = {{"a", 5, true}, {"b", 5, false}, {"c", 5, true}, {"d", 5, false},
            {"e", 6, true}, {"f", 6, false}, {"g", 6, true}, {"h", 6, false}};
  // 5 parts: positives {4, 2}, negatives {3, 1} → pairs (4,3) (4,1) (2,1) won, (2,3) lost: ¾.
  // 6 parts: positives {1, 1}, negatives {1, 0} → (1,1) ties ½ twice, (1,0) won twice: ¾.
  e.classifiers.push_back({"flow", "nf", {4, 3, 2, 1, 1, 1, 1, 0}, 1.5, {}, {3.5, 0.5, 2.5, 0.2, 1.2}});
  e.classifiers.push_back({"perfect", "perfect", {1, 0, 1, 0, 1, 0, 1, 0}, std::nullopt, {}, {}});
  e.val_labels = {true, false, true, false, true};
  return e;
}

TEST(Evaluation, AurocPerPartCountAndRatesAtTheThreshold) {
  const nlohmann::json m = analysis::evaluation_metrics(hand_evaluation());
  EXPECT_DOUBLE_EQ(m[0]["by_part_count"]["5"]["auroc"].get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(m[0]["by_part_count"]["6"]["auroc"].get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(m[1]["by_part_count"]["all"]["auroc"].get<double>(), 1.0);
  // At 1.5 on 5 parts: a (4) and c (2) predicted feasible, b (3) too: TPR 1, FPR ½.
  EXPECT_DOUBLE_EQ(m[0]["by_part_count"]["5"]["tpr"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(m[0]["by_part_count"]["5"]["fpr"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(m[0]["by_part_count"]["6"]["tpr"].get<double>(), 0.0);
  EXPECT_FALSE(m[1]["by_part_count"]["5"].contains("tpr"));
}

// On val, every positive scores above every negative from 1.2 up: the threshold at 1 % and 5 % val
// FPR is 1.2; on test it passes a (4), c (2) and b (3): TPR 2/4, FPR 1/4. Average precision on 5
// parts, ranked T F T F: ½·1 + ½·⅔.
TEST(Evaluation, OperatingPointsChosenOnValAndAveragePrecision) {
  const nlohmann::json m = analysis::evaluation_metrics(hand_evaluation());
  for (const char* rate : {"0.01", "0.05"}) {
    EXPECT_DOUBLE_EQ(m[0]["at_val_fpr"][rate]["threshold"].get<double>(), 1.2);
    EXPECT_DOUBLE_EQ(m[0]["at_val_fpr"][rate]["val_tpr"].get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(m[0]["at_val_fpr"][rate]["test_tpr"].get<double>(), 0.5);
    EXPECT_DOUBLE_EQ(m[0]["at_val_fpr"][rate]["test_fpr"].get<double>(), 0.25);
  }
  EXPECT_FALSE(m[1].contains("at_val_fpr"));  // no val scores
  EXPECT_NEAR(m[0]["by_part_count"]["5"]["average_precision"].get<double>(), 0.5 + 0.5 * 2.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(m[1]["by_part_count"]["all"]["average_precision"].get<double>(), 1.0);
  const std::string table = analysis::table1_markdown(hand_evaluation(), m);
  EXPECT_NE(table.find("| flow | 0.500 (0.250) | 0.500 (0.250) |"), std::string::npos) << table;
  EXPECT_NE(table.find("| perfect | – | – | 1.000 |"), std::string::npos) << table;
}

TEST(Evaluation, FilesLetAnyoneRecomputeTheTable) {
  test::TemporaryFolder folder;
  analysis::write_evaluation(hand_evaluation(), {{"note", "test"}}, folder.path());
  std::istringstream csv(test::read_text(folder.path() / "scores.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "id,n_parts,label,nf,perfect");
  std::vector<double> scores;
  std::vector<bool> positive;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string v; std::getline(fields, v, ',');) f.push_back(v);
    ASSERT_EQ(f.size(), 5u);
    if (f[1] != "5") continue;
    scores.push_back(std::stod(f[3]));
    positive.push_back(f[2] == "feasible");
  }
  EXPECT_DOUBLE_EQ(analysis::auroc(scores, positive), 0.75);
  const std::string table = test::read_text(folder.path() / "table1.md");
  EXPECT_NE(table.find("| flow | 0.750 | 0.750 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| perfect | 1.000 | 1.000 | 1.000 |"), std::string::npos) << table;
  const nlohmann::json results = nlohmann::json::parse(test::read_text(folder.path() / "results.json"));
  EXPECT_EQ(results["test_assemblies"], 8);
  EXPECT_EQ(results["run"]["note"], "test");
}

TEST(Evaluation, APartCountWithOneClassHasNoAuroc) {
  analysis::Evaluation e;
  e.rows = {{"a", 5, true}, {"b", 5, false}, {"c", 6, true}};
  e.classifiers.push_back({"x", "x", {1, 0, 1}, std::nullopt, {}, {}});
  const nlohmann::json m = analysis::evaluation_metrics(e);
  EXPECT_TRUE(m[0]["by_part_count"]["6"]["auroc"].is_null());
  EXPECT_NE(analysis::table1_markdown(e, m).find("| x | 1.000 | – |"), std::string::npos);
}

}  // namespace
}  // namespace feasiflow
