// The flow commands end to end with the model shipped in samples/data/model (made by
// scripts/train-shipped-model: the paper-size `feasiflow experiment table1`).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <algorithm>
#include <map>
#include <sstream>

#include "analysis/metrics/roc.h"
#include "analysis/model/feasibility_model.h"
#include "common/part_types.h"
#include "graph/encoder/grace_model.h"
#include "samples/dataset/dataset_reading.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using test::expect_one_line_error;
using test::run_cli;


// A small data set generated here, with the shipped encoder: train-flow runs the layer search and
// keeps the best; evaluate writes files from which its AUROCs can be recomputed.
class FlowCommandsOnAGeneratedSet : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new test::TemporaryFolder;
    ASSERT_EQ(run_cli({"generate", "--parts", "5", "--count", "80", "--seed", "11", "--out", data(), "--quiet"}).exit_code, 0);
  }
  static void TearDownTestSuite() { delete folder_; }
  static std::string data() { return (folder_->path() / "data").string(); }
  static test::TemporaryFolder* folder_;
};
test::TemporaryFolder* FlowCommandsOnAGeneratedSet::folder_ = nullptr;

TEST_F(FlowCommandsOnAGeneratedSet, TrainFlowKeepsTheBestLayerCount) {
  const std::string out = (folder_->path() / "model").string();
  const auto r = run_cli({"train-flow", "--data", data(), "--encoder", test::shipped_model() + "/encoder", "--base", "resampled",
                          "--layers", "1,2", "--epochs", "3", "--lr", "1e-3", "--out", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(test::read_text(out + "/model.json"));
  const auto& search = doc["report"]["layer_search"];
  ASSERT_EQ(search.size(), 2u);
  const int best = search[0]["val_auroc"].get<double>() >= search[1]["val_auroc"].get<double>() ? 1 : 2;
  EXPECT_EQ(doc["report"]["blocks"].get<int>(), best);
  EXPECT_EQ(doc["report"]["base"], "resampled");
  const auto flow = nlohmann::json::parse(test::read_text(out + "/flow/flow.json"));
  EXPECT_EQ(flow["config"]["blocks"].get<int>(), best);
  // The model records its domain: 5-part catalog designs; the 3-part l_joint is outside it (exit 5),
  // the set's own test designs are inside and get a verdict.
  EXPECT_EQ(doc["domain"]["parts"], nlohmann::json::array({5, 5}));
  EXPECT_EQ(run_cli({"score", test::sample_design("l_joint"), "--model", out, "--quiet"}).exit_code, 5);
  std::vector<std::string> args{"score", "--model", out, "--json", "--quiet"};
  for (const auto& row : samples::read_manifest(data())) {
    if (row.split == "test") args.push_back(data() + "/" + row.id);
  }
  const auto scored = run_cli(args);
  ASSERT_TRUE(scored.exit_code == 0 || scored.exit_code == 3) << scored.err;
  // The document bound first: a range-for over a member of a temporary would dangle.
  const nlohmann::json scored_doc = nlohmann::json::parse(scored.out);
  ASSERT_FALSE(scored_doc["designs"].empty());
  for (const auto& s : scored_doc["designs"]) {
    EXPECT_EQ(s["status"], s["feasible"].get<bool>() ? "feasible" : "infeasible") << s.dump();
  }
}

// δ for a target false-positive rate: the highest val TPR within 5 % val FPR, recorded as such.
TEST_F(FlowCommandsOnAGeneratedSet, TrainFlowSetsDeltaForATargetFalsePositiveRate) {
  const std::string out = (folder_->path() / "model_fpr").string();
  const auto r = run_cli({"train-flow", "--data", data(), "--encoder", test::shipped_model() + "/encoder", "--layers", "1", "--epochs", "2",
                          "--lr", "1e-3", "--delta-at-fpr", "0.05", "--out", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(test::read_text(out + "/model.json"));
  EXPECT_EQ(doc["report"]["delta"]["method"], "val_fpr");
  EXPECT_EQ(doc["report"]["delta"]["target_fpr"].get<double>(), 0.05);
  EXPECT_LE(doc["report"]["delta"]["val_fpr"].get<double>(), 0.05);
  // The rates recomputed from the val designs' scores as `score` gives them, against δ.
  std::vector<std::string> args{"score", "--model", out, "--json", "--quiet"};
  std::map<std::string, bool> label;
  for (const auto& row : samples::read_manifest(data())) {
    if (row.split != "val") continue;
    args.push_back(data() + "/" + row.id);
    label[row.id] = row.feasible == "true";
  }
  const auto scored = run_cli(args);
  ASSERT_TRUE(scored.exit_code == 0 || scored.exit_code == 3 || scored.exit_code == 5) << scored.err;
  const double delta = doc["delta"].get<double>();
  int positives = 0, negatives = 0, true_positives = 0, false_positives = 0;
  // The document bound first: a range-for over a member of a temporary would dangle.
  const nlohmann::json scored_doc = nlohmann::json::parse(scored.out);
  ASSERT_FALSE(scored_doc["designs"].empty());
  for (const auto& s : scored_doc["designs"]) {
    ASSERT_TRUE(s["score"].is_number()) << s.dump();
    const bool accepted = s["score"].get<double>() >= delta;
    (label.at(s["design"].get<std::string>()) ? positives : negatives) += 1;
    (label.at(s["design"].get<std::string>()) ? true_positives : false_positives) += accepted ? 1 : 0;
  }
  ASSERT_GT(positives, 0);
  ASSERT_GT(negatives, 0);
  EXPECT_NEAR(doc["report"]["delta"]["val_fpr"].get<double>(), static_cast<double>(false_positives) / negatives, 1e-9);
  EXPECT_NEAR(doc["report"]["delta"]["val_tpr"].get<double>(), static_cast<double>(true_positives) / positives, 1e-9);
  EXPECT_EQ(run_cli({"train-flow", "--data", data(), "--encoder", test::shipped_model() + "/encoder", "--delta-at-fpr", "1.5",
                     "--out", out + "_bad"}).exit_code, 2);
}

// A model scored by its near-miss ratio: train-flow fits the two Gaussians (the encoder's train
// embeddings against those of their near-misses) and sets δ on the ratio; score prints the ratio
// against δ; and evaluate's column for the model is its own near-miss-ratio row (the same
// near-misses, encoder and shrinkage grid), score for score.
TEST_F(FlowCommandsOnAGeneratedSet, TrainFlowWithTheNearMissRatioScoresByIt) {
  const std::string out = (folder_->path() / "model_ratio").string();
  const auto r = run_cli({"train-flow", "--data", data(), "--encoder", test::shipped_model() + "/encoder", "--layers", "1", "--epochs", "2",
                          "--lr", "1e-3", "--score", "near-miss-ratio", "--out", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(test::read_text(out + "/model.json"));
  EXPECT_EQ(doc["score"], "near_miss_ratio");
  EXPECT_TRUE(doc["files"].contains("near_miss_ratio.json"));
  EXPECT_EQ(doc["report"]["score"]["kind"], "near_miss_ratio");
  EXPECT_GT(doc["report"]["score"]["near_miss_designs"].get<int>(), doc["report"]["score"]["feasible_designs"].get<int>());
  EXPECT_EQ(doc["delta"].get<double>(), doc["report"]["delta"]["value"].get<double>());

  std::vector<std::string> args{"score", "--model", out, "--json", "--quiet"};
  for (const auto& row : samples::read_manifest(data())) {
    if (row.split == "test") args.push_back(data() + "/" + row.id);
  }
  const auto scored = run_cli(args);
  ASSERT_TRUE(scored.exit_code == 0 || scored.exit_code == 3) << scored.err;
  const auto rows = nlohmann::json::parse(scored.out)["designs"];
  ASSERT_FALSE(rows.empty());
  for (const auto& s : rows) {
    EXPECT_EQ(s["score_name"], "near-miss ratio");
    EXPECT_EQ(s["feasible"].get<bool>(), s["score"].get<double>() >= s["delta"].get<double>()) << s.dump();
    EXPECT_NE(s["score"].get<double>(), s["log_q"].get<double>());
  }
  const auto text = run_cli({"score", args[5], "--model", out, "--quiet"});
  EXPECT_NE(text.out.find(": near-miss ratio "), std::string::npos) << text.out;

  const std::string eval = (folder_->path() / "eval_ratio").string();
  const auto e = run_cli({"evaluate", "--data", data(), "--model", out, "--out", eval, "--quiet"});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NE(e.out.find("Feasibility model scored by its near-miss ratio"), std::string::npos) << e.out;
  std::istringstream csv(test::read_text(eval + "/scores.csv"));
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> header;
  for (std::stringstream fields(line); std::getline(fields, line, ',');) header.push_back(line);
  const auto column = [&](const std::string& name) { return std::find(header.begin(), header.end(), name) - header.begin(); };
  const auto model_column = column("model_near_miss_ratio"), baseline_column = column("near_miss_ratio");
  ASSERT_LT(model_column, static_cast<std::ptrdiff_t>(header.size()));
  ASSERT_LT(baseline_column, static_cast<std::ptrdiff_t>(header.size()));
  int designs = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    for (std::stringstream fields(line); std::getline(fields, line, ',');) f.push_back(line);
    EXPECT_NEAR(std::stod(f[static_cast<std::size_t>(model_column)]), std::stod(f[static_cast<std::size_t>(baseline_column)]), 1e-9) << f[0];
    ++designs;
  }
  EXPECT_GT(designs, 10);

  // The report of a ratio model: each design's score as `score` gives it for the same designs, the
  // score's own histogram with δ, and a counterfactual searched on the ratio from the design's own
  // score (scored alone there: the float32 encoder's batch may move the last digits).
  const std::string reported = (folder_->path() / "report_ratio").string();
  const auto report = run_cli({"report", args[5], args[6], "--model", out, "--out", reported, "--quiet"});
  ASSERT_TRUE(report.exit_code == 0 || report.exit_code == 3) << report.err;
  const auto two = nlohmann::json::parse(run_cli({"score", args[5], args[6], "--model", out, "--json", "--quiet"}).out)["designs"];
  const nlohmann::json summary = nlohmann::json::parse(test::read_text(reported + "/summary.json"));
  EXPECT_EQ(summary["score"], "near_miss_ratio");
  ASSERT_EQ(summary["designs"].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const double score = two[i]["score"].get<double>();
    EXPECT_EQ(summary["designs"][i]["score"].get<double>(), score) << i;
    const auto& explanation = summary["designs"][i]["explanation"];
    if (!two[i]["feasible"].get<bool>()) {
      EXPECT_NEAR(explanation["counterfactual"]["score_before"].get<double>(), score, 1e-5 * std::abs(score)) << i;
    }
  }
  EXPECT_TRUE(std::filesystem::exists(reported + "/score.png"));
  expect_one_line_error(run_cli({"train-flow", "--data", data(), "--encoder", test::shipped_model() + "/encoder", "--near-misses", "3",
                                 "--out", out + "_bad"}),
                        "--near-misses");
}

// The spread embedding (twice the encoder's hidden values) through train-flow, score, explain and
// evaluate: the flow and the ratio are fit on 2 · hidden values, and the model loads, scores by its
// ratio and is explained (its gradient checked against finite differences by the encoder's tests).
TEST_F(FlowCommandsOnAGeneratedSet, TrainFlowOnTheSpreadEmbeddingFitsTwiceTheValues) {
  const std::string out = (folder_->path() / "model_spread").string();
  const auto r = run_cli({"train-flow", "--data", data(), "--encoder", test::shipped_model() + "/encoder", "--layers", "1", "--epochs", "2",
                          "--lr", "1e-3", "--score", "near-miss-ratio", "--embedding", "surface_messages_spread", "--out", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const int hidden = nlohmann::json::parse(test::read_text(test::shipped_model() + "/encoder/model.json"))["config"]["hidden"].get<int>();
  EXPECT_EQ(nlohmann::json::parse(test::read_text(out + "/flow/flow.json"))["config"]["dim"].get<int>(), 2 * hidden);
  EXPECT_EQ(nlohmann::json::parse(test::read_text(out + "/near_miss_ratio.json"))["feasible"]["mean"].size(), static_cast<std::size_t>(2 * hidden));
  EXPECT_EQ(nlohmann::json::parse(test::read_text(out + "/encoder/model.json"))["embedding"], "surface_messages_spread");
  std::string design;
  for (const auto& row : samples::read_manifest(data())) {
    if (row.split == "test" && design.empty()) design = data() + "/" + row.id;
  }
  const auto scored = run_cli({"score", design, "--model", out, "--json", "--quiet"});
  ASSERT_TRUE(scored.exit_code == 0 || scored.exit_code == 3) << scored.err;
  EXPECT_EQ(nlohmann::json::parse(scored.out)["designs"][0]["score_name"], "near-miss ratio");
  const auto explained = run_cli({"explain", design, "--model", out, "--out", (folder_->path() / "explain_spread").string(), "--quiet"});
  ASSERT_EQ(explained.exit_code, 0) << explained.err;
  const auto map = nlohmann::json::parse(test::read_text(folder_->path() / "explain_spread/gradient_map.json"));
  EXPECT_FALSE(map["parts"].empty());

  // Given twice, the model gets two rows and columns, the second numbered, and its row names its embedding.
  const std::string eval = (folder_->path() / "eval_spread").string();
  const auto e = run_cli({"evaluate", "--data", data(), "--model", out, "--model", out, "--near-misses", "0", "--out", eval, "--quiet"});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const std::string header = test::read_text(eval + "/scores.csv").substr(0, test::read_text(eval + "/scores.csv").find('\n'));
  EXPECT_NE(header.find(",model_near_miss_ratio,model_near_miss_ratio_2,"), std::string::npos) << header;
  EXPECT_NE(e.out.find("near-miss ratio (Gaussians on GRACE surface_messages_spread embeddings) |"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("near-miss ratio (Gaussians on GRACE surface_messages_spread embeddings) (2) |"), std::string::npos) << e.out;
}

// Several encoders (here the shipped one and a GRACE of 8 channels trained for one epoch on this
// set): a model on each, the best val AUROC of the model's score kept, the search recorded.
TEST_F(FlowCommandsOnAGeneratedSet, TrainFlowOnSeveralEncodersKeepsTheBestValScore) {
  const std::string small = (folder_->path() / "grace_small").string();
  const auto grace = run_cli({"train-grace", "--data", data(), "--out", small, "--epochs", "1", "--hidden", "8", "--quiet"});
  ASSERT_EQ(grace.exit_code, 0) << grace.err;
  const std::string out = (folder_->path() / "model_two_encoders").string();
  const auto r = run_cli({"train-flow", "--data", data(), "--encoder", test::shipped_model() + "/encoder," + small, "--layers", "1",
                          "--epochs", "2", "--lr", "1e-3", "--score", "near-miss-ratio", "--out", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = nlohmann::json::parse(test::read_text(out + "/model.json"))["report"];
  const auto& search = report["encoder_search"];
  ASSERT_EQ(search.size(), 2u);
  EXPECT_EQ(search[0]["encoder"], test::shipped_model() + "/encoder");
  EXPECT_EQ(search[1]["encoder"], small);
  const std::size_t best = search[1]["val_auroc"].get<double>() > search[0]["val_auroc"].get<double>() ? 1 : 0;
  EXPECT_EQ(report["provenance"]["encoder"], search[best]["encoder"]);
  const auto ratio = nlohmann::json::parse(test::read_text(out + "/near_miss_ratio.json"));
  EXPECT_EQ(ratio["val_auroc"].get<double>(), search[best]["val_auroc"].get<double>());
  const int hidden = best == 0 ? nlohmann::json::parse(test::read_text(test::shipped_model() + "/encoder/model.json"))["config"]["hidden"].get<int>() : 8;
  EXPECT_EQ(nlohmann::json::parse(test::read_text(out + "/encoder/model.json"))["config"]["hidden"].get<int>(), hidden);
}

// --ensemble: a row after the models' own, whose test scores are the mean of the models' scores
// standardised by the val means and standard deviations it reports (recomputed here from
// scores.csv), and the same ensemble made a model scores each design as the row does. One model is
// no ensemble: a one-line error, exit code 2, no output.
TEST_F(FlowCommandsOnAGeneratedSet, EvaluateEnsembleAveragesTheModelsStandardisedScores) {
  const std::string second = (folder_->path() / "model_for_ensemble").string();
  const auto trained = run_cli({"train-flow", "--data", data(), "--encoder", test::shipped_model() + "/encoder", "--layers", "1", "--epochs",
                                "2", "--lr", "1e-3", "--score", "near-miss-ratio", "--out", second, "--quiet"});
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  const std::string out = (folder_->path() / "eval_ensemble").string();
  const auto r = run_cli({"evaluate", "--data", data(), "--model", test::shipped_model(), "--model", second, "--ensemble", "--near-misses",
                          "0", "--out", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto results = nlohmann::json::parse(test::read_text(out + "/results.json"));
  const auto& ensemble = results["classifiers"][2];
  ASSERT_EQ(ensemble["column"], "model_ensemble");
  EXPECT_NE(r.out.find("| Ensemble of the 2 models above it (their scores standardised on val, averaged) |"), std::string::npos) << r.out;
  EXPECT_EQ(ensemble["details"]["members"], nlohmann::json({"nf_resampled", "model_near_miss_ratio"}));
  std::istringstream csv(test::read_text(out + "/scores.csv"));
  std::string line;
  std::getline(csv, line);
  ASSERT_EQ(line.rfind("id,n_parts,label,nf_resampled,model_near_miss_ratio,model_ensemble,", 0), 0u) << line;
  std::size_t designs = 0;
  while (std::getline(csv, line)) {
    std::stringstream fields(line);
    std::vector<std::string> f;
    for (std::string v; std::getline(fields, v, ',');) f.push_back(v);
    double expected = 0.0;
    for (int m = 0; m < 2; ++m) {
      expected += 0.5 * (std::stod(f[3 + m]) - ensemble["details"]["val_mean"][m].get<double>()) / ensemble["details"]["val_std"][m].get<double>();
    }
    EXPECT_NEAR(std::stod(f[5]), expected, 1e-9 * (1.0 + std::abs(expected))) << f[0];
    ++designs;
  }
  EXPECT_EQ(designs, results["test_assemblies"].get<std::size_t>());

  const std::string refused = (folder_->path() / "eval_ensemble_one").string();
  expect_one_line_error(run_cli({"evaluate", "--data", data(), "--model", second, "--ensemble", "--out", refused, "--quiet"}), "--ensemble");
  EXPECT_FALSE(std::filesystem::exists(refused));

  // The same ensemble as a model (`ensemble`): score gives each test design the row's score and
  // compares it with the row's δ; one model is no ensemble.
  const std::string model = (folder_->path() / "ensemble_model").string();
  const auto made = run_cli({"ensemble", "--data", data(), "--model", test::shipped_model(), "--model", second, "--out", model, "--quiet"});
  ASSERT_EQ(made.exit_code, 0) << made.err;
  std::map<std::string, double> row_score;
  std::istringstream again(test::read_text(out + "/scores.csv"));
  std::getline(again, line);
  while (std::getline(again, line)) {
    std::stringstream fields(line);
    std::vector<std::string> f;
    for (std::string v; std::getline(fields, v, ',');) f.push_back(v);
    row_score[f[0]] = std::stod(f[5]);
  }
  std::vector<std::string> args{"score", "--model", model, "--json", "--quiet"};
  for (const auto& row : samples::read_manifest(data())) {
    if (row.split == "test") args.push_back(data() + "/" + row.id);
  }
  const auto scored = run_cli(args);
  ASSERT_TRUE(scored.exit_code == 0 || scored.exit_code == 3 || scored.exit_code == 5) << scored.err;
  const auto rows = nlohmann::json::parse(scored.out)["designs"];
  ASSERT_EQ(rows.size(), designs);
  for (const auto& s : rows) {
    const std::string id = s["design"];
    ASSERT_TRUE(row_score.count(id)) << id;
    EXPECT_NEAR(s["score"].get<double>(), row_score[id], 1e-9 * (1.0 + std::abs(row_score[id]))) << id;
    EXPECT_EQ(s["delta"].get<double>(), ensemble["threshold"].get<double>()) << id;
    if (s["status"] == "out_of_domain") {
      EXPECT_TRUE(s["feasible"].is_null()) << id;
    } else {
      EXPECT_EQ(s["feasible"].get<bool>(), s["score"].get<double>() >= s["delta"].get<double>()) << id;
    }
    EXPECT_EQ(s["member_scores"].size(), 2u) << id;
  }
  // explain takes the ensemble as it takes one model: its map states the ensemble's score.
  const std::string explained = (folder_->path() / "explained").string();
  const auto explain = run_cli({"explain", test::sample_design("five_parts_buildable"), "--model", model, "--out", explained, "--quiet"});
  ASSERT_EQ(explain.exit_code, 0) << explain.err;
  const nlohmann::json map = nlohmann::json::parse(test::read_text(explained + "/gradient_map.json"));
  const auto one = run_cli({"score", test::sample_design("five_parts_buildable"), "--model", model, "--json", "--quiet"});
  const nlohmann::json one_doc = nlohmann::json::parse(one.out);
  EXPECT_EQ(map["score_name"], "ensemble of 2 standardised scores");
  EXPECT_NEAR(map["score"].get<double>(), one_doc["designs"][0]["score"].get<double>(), 1e-9);
  // The report takes the ensemble: each test design's score and δ as `score` gives them, and its
  // Table 1 the members' rows, then the ensemble's with exactly those scores.
  const std::string reported = (folder_->path() / "reported").string();
  const auto report = run_cli({"report", "--data", data(), "--model", model, "--out", reported, "--no-counterfactuals", "--quiet"});
  ASSERT_EQ(report.exit_code, 0) << report.err;
  const nlohmann::json summary = nlohmann::json::parse(test::read_text(reported + "/summary.json"));
  EXPECT_EQ(summary["score"], "ensemble");
  std::map<std::string, double> scored_by_command;
  for (const auto& s : rows) scored_by_command[s["design"].get<std::string>()] = s["score"].get<double>();
  ASSERT_EQ(summary["designs"].size(), designs);
  for (const auto& d : summary["designs"]) {
    EXPECT_EQ(d["score"].get<double>(), scored_by_command.at(d["design"].get<std::string>())) << d["design"];
    EXPECT_EQ(d["score_name"], "ensemble of 2 standardised scores");
  }
  const auto& report_rows = summary["evaluation"];
  ASSERT_GE(report_rows.size(), 3u);
  EXPECT_EQ(report_rows[0]["column"], "nf_resampled");
  EXPECT_EQ(report_rows[1]["column"], "model_near_miss_ratio");
  EXPECT_EQ(report_rows[2]["column"], "model_ensemble");
  std::vector<double> ensemble_scores;
  std::vector<bool> labels;
  for (const auto& d : summary["designs"]) {
    ensemble_scores.push_back(d["score"].get<double>());
    labels.push_back(d["label_feasible"].get<bool>());
  }
  EXPECT_NEAR(report_rows[2]["by_part_count"]["all"]["auroc"].get<double>(), analysis::auroc(ensemble_scores, labels), 1e-12);
  // analyse takes it too: the views of its first member's flow, no δ (the score is not log q).
  const std::string analysed = (folder_->path() / "analysed").string();
  const auto analyse = run_cli({"analyse", "--data", data(), "--model", model, "--out", analysed, "--split", "all", "--iterations", "250", "--quiet"});
  ASSERT_EQ(analyse.exit_code, 0) << analyse.err;
  const nlohmann::json ablation = nlohmann::json::parse(test::read_text(analysed + "/ablation.json"));
  EXPECT_TRUE(ablation["delta"].is_null());
  const nlohmann::json shipped_ablation = [&] {
    const std::string out = (folder_->path() / "analysed_first_member").string();
    EXPECT_EQ(run_cli({"analyse", "--data", data(), "--model", test::shipped_model(), "--out", out, "--split", "all", "--iterations", "250", "--quiet"}).exit_code, 0);
    return nlohmann::json::parse(test::read_text(out + "/ablation.json"));
  }();
  EXPECT_EQ(ablation["log_q"], shipped_ablation["log_q"]);
  expect_one_line_error(run_cli({"ensemble", "--data", data(), "--model", second, "--out", (folder_->path() / "one").string()}), "--model");
  EXPECT_FALSE(std::filesystem::exists(folder_->path() / "one"));
}

// Two ranks train the flows data-parallel (each its share of every batch, gradients summed over
// c10d/Gloo; the 20 training vectors in batches of 19 and 1, the second a row one rank lacks): the model is the
// one process's up to the order of floating-point sums — the training NLL of every epoch within
// 1e-5 relative, the same kept layer count, and log q of the test designs within 1e-3 — and only
// rank 0 writes it. The resampled base draws random proposals every step: they stay in step too.
TEST_F(FlowCommandsOnAGeneratedSet, TrainFlowOnTwoRanksTrainsTheModelOfOneProcess) {
#ifndef FEASIFLOW_WITH_MPI
  GTEST_SKIP() << "built without MPI (FEASIFLOW_MPI=OFF)";
#endif
  auto train = [&](const std::string& name) {
    return std::vector<std::string>{"train-flow", "--data", data(), "--encoder", test::shipped_model() + "/encoder", "--base", "resampled",
                                    "--layers", "1,2", "--epochs", "3", "--lr", "1e-3", "--batch-size", "19", "--threads", "1",
                                    "--out", (folder_->path() / name).string(), "--quiet"};
  };
  const auto one = run_cli(train("flow_one")), two = test::run_cli_on_ranks(2, train("flow_two"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const auto flow_one = nlohmann::json::parse(test::read_text(folder_->path() / "flow_one/flow/flow.json"));
  const auto flow_two = nlohmann::json::parse(test::read_text(folder_->path() / "flow_two/flow/flow.json"));
  EXPECT_EQ(flow_two["config"], flow_one["config"]);
  EXPECT_EQ(flow_one["training"]["train_vectors"].get<int>() % 19, 1);
  const auto& h1 = flow_one["training"]["history"];
  const auto& h2 = flow_two["training"]["history"];
  ASSERT_EQ(h1.size(), 3u);
  ASSERT_EQ(h2.size(), 3u);
  for (std::size_t e = 0; e < 3; ++e) {
    const double a = h1[e]["train_nll"], b = h2[e]["train_nll"];
    EXPECT_NEAR(b, a, 1e-5 * std::abs(a)) << "epoch " << e + 1;
  }
  std::vector<std::string> designs;
  for (const auto& row : samples::read_manifest(data())) {
    if (row.split == "test") designs.push_back(data() + "/" + row.id);
  }
  std::vector<nlohmann::json> scored;
  for (const std::string name : {"flow_one", "flow_two"}) {
    std::vector<std::string> args{"score", "--model", (folder_->path() / name).string(), "--json", "--quiet"};
    args.insert(args.end(), designs.begin(), designs.end());
    const auto r = run_cli(args);
    ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.err;
    scored.push_back(nlohmann::json::parse(r.out)["designs"]);
  }
  ASSERT_EQ(scored[0].size(), designs.size());
  ASSERT_EQ(scored[1].size(), designs.size());
  for (std::size_t i = 0; i < designs.size(); ++i) {
    EXPECT_NEAR(scored[1][i]["log_q"].get<double>(), scored[0][i]["log_q"].get<double>(), 1e-3) << designs[i];
  }
}

TEST_F(FlowCommandsOnAGeneratedSet, EvaluateWritesRecomputableTables) {
  const std::string out = (folder_->path() / "eval").string();
  const auto r = run_cli({"evaluate", "--data", data(), "--model", test::shipped_model(), "--out", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("OC-SVM on GRACE embeddings"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("GRACE sequencing"), std::string::npos) << r.out;
  const auto results = nlohmann::json::parse(test::read_text(out + "/results.json"));
  std::istringstream csv(test::read_text(out + "/scores.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "id,n_parts,label,nf_resampled,oc_svm,knn_distance,mahalanobis,isolation_forest,deep_svdd,near_miss_ratio,embedding_svm,"
                  "grace_sequencing,"
                  "best_statistic,statistics_logistic,statistics_boosted");
  EXPECT_NE(r.out.find("uses labels"), std::string::npos) << r.out;
  constexpr int kClassifiers = 12;
  std::vector<std::vector<double>> columns(kClassifiers);
  std::vector<bool> positive;
  while (std::getline(csv, line)) {
    std::stringstream fields(line);
    std::vector<std::string> f;
    for (std::string v; std::getline(fields, v, ',');) f.push_back(v);
    positive.push_back(f[2] == "feasible");
    for (int c = 0; c < kClassifiers; ++c) columns[c].push_back(std::stod(f[3 + c]));
  }
  EXPECT_EQ(positive.size(), results["test_assemblies"].get<std::size_t>());
  for (int c = 0; c < kClassifiers; ++c) {
    EXPECT_NEAR(analysis::auroc(columns[c], positive), results["classifiers"][c]["by_part_count"]["all"]["auroc"].get<double>(), 1e-12);
  }
}

// On two ranks each loads and measures its blocks of the splits (train and val cut after 16
// designs) and rank 0 fits and scores the classifiers: table1.md, results.json and scores.csv, and
// the table printed, byte for byte those of one process.
TEST_F(FlowCommandsOnAGeneratedSet, EvaluateOnTwoRanksWritesTheFilesOfOneProcess) {
#ifndef FEASIFLOW_WITH_MPI
  GTEST_SKIP() << "built without MPI (FEASIFLOW_MPI=OFF)";
#endif
  const auto evaluate = [&](const std::string& name) {
    return std::vector<std::string>{"evaluate", "--data", data(), "--model", test::shipped_model(), "--out", (folder_->path() / name).string(),
                                    "--quiet"};
  };
  ASSERT_GT(samples::manifest_rows(data(), "val", false).size(), 16u);
  const auto one = run_cli(evaluate("eval_one")), two = test::run_cli_on_ranks(2, evaluate("eval_two"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(two.out, one.out);
  const auto files = test::files_of(folder_->path() / "eval_one");
  EXPECT_EQ(files.size(), 3u);
  EXPECT_EQ(test::files_of(folder_->path() / "eval_two"), files);
}

TEST_F(FlowCommandsOnAGeneratedSet, AnalyseWritesAblationTsneAndSimilarity) {
  const std::string out = (folder_->path() / "analyse").string();
  const auto r = run_cli({"analyse", "--data", data(), "--model", test::shipped_model(), "--out", out, "--split", "all", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto ablation = nlohmann::json::parse(test::read_text(out + "/ablation.json"));
  const auto tsne = nlohmann::json::parse(test::read_text(out + "/tsne.json"));
  const auto similarity = nlohmann::json::parse(test::read_text(out + "/similarity.json"));
  const std::size_t n = ablation["assemblies"].size();
  ASSERT_GT(n, 60u);
  ASSERT_EQ(ablation["terms"].size(), 3u);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(ablation["log_q"][i].get<double>(), ablation["base"][i].get<double>() + ablation["log_det"][i].get<double>(), 1e-3);
  }
  EXPECT_EQ(tsne["input"]["points"].size(), n);
  EXPECT_EQ(tsne["latent"]["points"].size(), n);
  EXPECT_GT(tsne["input"]["trustworthiness_k10"].get<double>(), 0.9);
  EXPECT_EQ(similarity["latent"]["matrix"].size(), n);
  EXPECT_NEAR(similarity["input"]["matrix"][0][0].get<double>(), 1.0, 1e-9);
}

// A user's own catalog end to end: one command makes the data set, GRACE, both flows and Table 1;
// the model scores that catalog's designs, refuses the paper's parts by name, and the paper's
// encoder is refused for a flow on this catalog's data set, before any flow is trained.
// The experiment under the general cell: its data set and every model it trains record that cell
// (explain and report then check counterfactuals under it); an unknown cell is refused first.
TEST(Pipeline, Table1UnderTheGeneralCellRecordsItsCell) {
  test::TemporaryFolder folder;
  const std::string out = (folder.path() / "run").string();
  const auto refused = run_cli({"experiment", "table1", "--small", "--robot", "no_such_cell", "--out", out, "--quiet"});
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("no_such_cell"), std::string::npos) << refused.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  const auto r = run_cli({"experiment", "table1", "--small", "--robot", "general", "--parts", "5", "--counts", "40", "--grace-epochs", "1",
                          "--gaussian-layers", "1", "--resampled-layers", "1", "--flow-epochs", "2", "--no-near-miss-ratio", "--out", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(test::read_text(out + "/data/dataset.json"))["robot"]["cell"], "general");
  for (const char* model : {"/nf_gaussian", "/nf_resampled"}) {
    EXPECT_EQ(analysis::FeasibilityModel::load(out + model).robot.cell, graph::CellKind::general) << model;
    // … and the geometry options its embeddings were made with.
    const auto doc = nlohmann::json::parse(test::read_text(out + model + "/model.json"));
    EXPECT_EQ(doc["geometry"]["contact"]["max_gap_mm"], 0.5) << model;
    EXPECT_EQ(doc["geometry"]["distance"]["radius_mm"], 100.0) << model;
  }
}

TEST(Pipeline, ACatalogOfOnesOwnPartsGivesADataSetAModelAndItsTable1) {
  test::TemporaryFolder folder;
  const std::string catalog = (folder.path() / "catalog").string(), out = (folder.path() / "run").string();
  ASSERT_EQ(run_cli({"parts", "--catalog", "flat-pack", "--out", catalog, "--quiet"}).exit_code, 0);
  // Settings of the ratio models that cannot be met are refused before anything is made.
  for (const auto& [flag, args] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"--grace-trainings", {"--grace-trainings", "2", "--no-near-miss-ratio"}},
           {"--ratio-layers", {"--ratio-layers", "4", "--no-near-miss-ratio"}},
           {"--ratio-embeddings", {"--ratio-embeddings", "surface_messages_spread,surface_messages_spread"}},
           {"--ratio-layers", {"--ratio-layers", "0"}}}) {
    std::vector<std::string> command{"experiment", "table1", "--small", "--out", out, "--quiet"};
    command.insert(command.end(), args.begin(), args.end());
    const auto refused = run_cli(command);
    EXPECT_EQ(refused.exit_code, 2) << flag;
    EXPECT_NE(refused.err.find(flag), std::string::npos) << refused.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << flag;
  }
  const auto r = run_cli({"experiment", "table1", "--small", "--catalog", catalog + "/catalog.json", "--parts", "5", "--counts", "60",
                          "--grace-epochs", "2", "--gaussian-layers", "2", "--resampled-layers", "1", "--flow-epochs", "3",
                          "--grace-trainings", "2", "--ratio-layers", "1", "--out", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("GRACE + NF, Gaussian base, 2 layers"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(out + "/table1.md"));
  // Two GRACE trainings (seeds 1 and 2), a near-miss ratio model on each embedding of each and
  // their ensemble's row.
  EXPECT_EQ(nlohmann::json::parse(test::read_text(out + "/grace_seed2/model.json"))["training"]["seed"], 2);
  const std::vector<std::pair<std::string, graph::GraceEmbedding>> ratios{
      {"/near_miss_ratio", graph::GraceEmbedding::surface_messages_spread},
      {"/near_miss_ratio_seed2", graph::GraceEmbedding::surface_messages_spread},
      {"/near_miss_ratio_surface_messages_extremes", graph::GraceEmbedding::surface_messages_extremes},
      {"/near_miss_ratio_surface_messages_extremes_seed2", graph::GraceEmbedding::surface_messages_extremes}};
  for (const auto& [folder, embedding] : ratios) {
    const analysis::FeasibilityModel m = analysis::FeasibilityModel::load(out + folder);
    ASSERT_TRUE(m.near_miss_ratio.has_value()) << folder;
    EXPECT_EQ(m.encoder.embedding(), embedding) << folder;
    EXPECT_EQ(m.report["provenance"]["encoder"], std::string(folder.find("seed2") != std::string::npos ? "grace_seed2" : "grace") + "/ of the experiment folder");
  }
  const auto results = nlohmann::json::parse(test::read_text(out + "/results.json"));
  const auto& classifiers = results["classifiers"];
  ASSERT_GE(classifiers.size(), 7u);
  EXPECT_EQ(classifiers[2]["column"], "model_near_miss_ratio");
  EXPECT_EQ(classifiers[5]["column"], "model_near_miss_ratio_4");
  EXPECT_EQ(classifiers[6]["column"], "model_ensemble");
  EXPECT_EQ(classifiers[6]["details"]["members"].size(), 4u);
  // The same ensemble as a model (ensemble/): the row's val statistics and δ, and score takes it.
  const auto ensemble = nlohmann::json::parse(test::read_text(out + "/ensemble/ensemble.json"));
  ASSERT_EQ(ensemble["val_mean"].size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const double row_mean = classifiers[6]["details"]["val_mean"][k].get<double>();
    EXPECT_NEAR(ensemble["val_mean"][k].get<double>(), row_mean, 1e-9 * (1.0 + std::abs(row_mean))) << k;
  }
  EXPECT_NEAR(ensemble["delta"].get<double>(), classifiers[6]["threshold"].get<double>(), 1e-9);
  const auto scored_by_ensemble = run_cli({"score", test::sample_design("five_parts_buildable"), "--model", out + "/ensemble", "--quiet"});
  EXPECT_NE(scored_by_ensemble.out.find("ensemble of 4 standardised scores"), std::string::npos) << scored_by_ensemble.out << scored_by_ensemble.err;
  // Run again with three trainings and the reference embedding for the flows: the two finished
  // trainings are kept (their flows on the embedding asked for) and the third is trained; then one
  // whose description no longer loads is trained again.
  const auto again = run_cli({"experiment", "table1", "--small", "--catalog", catalog + "/catalog.json", "--parts", "5", "--counts", "60",
                              "--grace-epochs", "2", "--gaussian-layers", "2", "--resampled-layers", "1", "--flow-epochs", "3",
                              "--embedding", "part_mean", "--grace-trainings", "3", "--ratio-layers", "1", "--ratio-embeddings",
                              "surface_messages_spread", "--out", out});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find("keeping grace/"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("keeping grace_seed2/"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("into grace_seed3"), std::string::npos) << again.err;
  EXPECT_EQ(analysis::FeasibilityModel::load(out + "/nf_gaussian").encoder.embedding(), graph::GraceEmbedding::part_mean);
  EXPECT_EQ(nlohmann::json::parse(test::read_text(out + "/results.json"))["classifiers"][5]["column"], "model_ensemble");
  auto broken = nlohmann::json::parse(test::read_text(out + "/grace_seed3/model.json"));
  broken["format_version"] = 999;
  test::write_text(out + "/grace_seed3/model.json", broken.dump());
  const auto third = run_cli({"experiment", "table1", "--small", "--catalog", catalog + "/catalog.json", "--parts", "5", "--counts", "60",
                              "--grace-epochs", "2", "--gaussian-layers", "2", "--resampled-layers", "1", "--flow-epochs", "3",
                              "--grace-trainings", "3", "--ratio-layers", "1", "--ratio-embeddings", "surface_messages_spread", "--out", out});
  ASSERT_EQ(third.exit_code, 0) << third.err;
  EXPECT_NE(third.err.find("training grace_seed3/ again"), std::string::npos) << third.err;
  EXPECT_NE(third.err.find("keeping grace_seed2/"), std::string::npos) << third.err;
  EXPECT_EQ(common::read_part_catalog(out + "/data/parts/catalog.json").name, "flat-pack");
  const auto model = nlohmann::json::parse(test::read_text(out + "/nf_gaussian/model.json"));
  EXPECT_EQ(model["catalog"]["name"], "flat-pack");
  EXPECT_EQ(analysis::FeasibilityModel::load(out + "/nf_gaussian").encoder.part_types(),
            (std::vector<std::string>{"side_panel_400", "side_panel_600", "shelf_board_400", "corner_block"}));

  std::vector<std::string> args{"score", "--model", out + "/nf_gaussian", "--json", "--quiet"};
  for (const auto& row : samples::read_manifest(out + "/data")) {
    if (row.split == "test") args.push_back(out + "/data/" + row.id);
  }
  const auto scored = run_cli(args);
  ASSERT_TRUE(scored.exit_code == 0 || scored.exit_code == 3) << scored.err;
  const nlohmann::json scored_doc = nlohmann::json::parse(scored.out);
  ASSERT_FALSE(scored_doc["designs"].empty());
  for (const auto& s : scored_doc["designs"]) EXPECT_NE(s["status"], "out_of_domain") << s.dump();

  const auto foreign = run_cli({"score", test::sample_design("l_joint"), "--model", out + "/nf_gaussian", "--json", "--quiet"});
  EXPECT_EQ(foreign.exit_code, 5) << foreign.err;
  EXPECT_NE(foreign.out.find("is of type profile_200"), std::string::npos) << foreign.out;

  // Its own encoder first, then one of another catalog: refused before any flow is trained.
  const auto mismatched = run_cli({"train-flow", "--data", out + "/data", "--encoder", out + "/grace," + test::shipped_model() + "/encoder",
                                   "--layers", "1", "--epochs", "1", "--out", (folder.path() / "m").string()});
  EXPECT_EQ(mismatched.exit_code, 2);
  EXPECT_NE(mismatched.err.find("another catalog"), std::string::npos) << mismatched.err;
  EXPECT_EQ(mismatched.err.find("training flows"), std::string::npos) << mismatched.err;
  EXPECT_FALSE(std::filesystem::exists(folder.path() / "m"));
}

}  // namespace
}  // namespace feasiflow
