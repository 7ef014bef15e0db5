// The flow commands end to end with the model shipped in samples/data/model (made by
// scripts/train-shipped-model: the paper-size `feasiflow experiment table1`).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>

#include <nlohmann/json.hpp>
#include <sstream>

#include "analysis/metrics/roc.h"
#include "analysis/model/feasibility_model.h"
#include "graph/encoder/grace_model.h"
#include "samples/dataset/dataset_reading.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using test::expect_one_line_error;
using test::run_cli;


// The shipped model was trained on 5- and 6-part designs: the sample designs (3, 8 and 4 parts) are
// outside its domain, each saying so, and the exit code is 5; log q and its terms are still given.
TEST(ScoreCommand, ReportsLogQWithItsTermsAndSaysWhenADesignIsOutsideTheDomain) {
  const auto r = run_cli({"score", test::sample_design("l_joint"), test::sample_design("frame"), test::sample_design("floating_part"), "--model", test::shipped_model(), "--json"});
  EXPECT_EQ(r.exit_code, 5) << r.err;
  const auto out = nlohmann::json::parse(r.out);
  EXPECT_EQ(out["schema"], "feasiflow.score");
  EXPECT_EQ(out["schema_version"], 1);
  const auto& doc = out["designs"];
  ASSERT_EQ(doc.size(), 3u);
  const auto model = nlohmann::json::parse(test::read_text(test::shipped_model() + "/model.json"));
  for (const auto& s : doc) {
    EXPECT_NEAR(s["log_q"].get<double>(), s["base"].get<double>() + s["log_det"].get<double>(), 1e-3);
    EXPECT_EQ(s["delta"].get<double>(), model["delta"].get<double>());
    // Outside the domain there is no verdict: null, with the status saying why.
    EXPECT_TRUE(s["feasible"].is_null()) << s.dump();
    EXPECT_EQ(s["status"], "out_of_domain");
    EXPECT_EQ(s["path"].get<std::string>().find(s["design"].get<std::string>()) != std::string::npos, true) << s.dump();
  }
  EXPECT_NE(doc[0]["out_of_domain"][0].get<std::string>().find("3 parts, trained on 5–6"), std::string::npos) << doc[0].dump();
  const auto text = run_cli({"score", test::sample_design("l_joint"), "--model", test::shipped_model()});
  EXPECT_NE(text.out.find("OUTSIDE THE MODEL'S DOMAIN (3 parts, trained on 5–6)"), std::string::npos) << text.out;
  // Numbers for people: log q far outside the training range in scientific notation, never as a
  // run of dozens of digits (the JSON keeps full precision).
  const auto far = run_cli({"score", test::sample_design("l_joint"), test::sample_design("frame"), test::sample_design("floating_part"), "--model", test::shipped_model()});
  EXPECT_FALSE(std::regex_search(far.out, std::regex("[0-9]{9}"))) << far.out;
  for (const auto& s : doc) {
    if (std::abs(s["log_q"].get<double>()) >= 1e6) {
      EXPECT_NE(far.out.find("e+"), std::string::npos) << far.out;
    }
  }
  // The same designs one at a time give the same numbers (batching changes nothing but the order
  // of float32 sums: a relative 1e-6, a few units in the last place).
  const auto one = nlohmann::json::parse(run_cli({"score", test::sample_design("frame"), "--model", test::shipped_model(), "--json"}).out)["designs"];
  const double log_q = doc[1]["log_q"].get<double>();
  EXPECT_NEAR(one[0]["log_q"].get<double>(), log_q, 1e-5 * std::max(1.0, std::abs(log_q)));
}

// 16-bit flow weights give the float32 verdicts and log q within 0.05 (fp16) or 0.3 (bf16): on 452
// generated designs the shipped 20-block flow's log q changes by 0.016 and 0.11 at most
// (docs/results/flow-speed.md). An unknown form is refused.
TEST(ScoreCommand, SixteenBitFlowWeightsKeepTheVerdicts) {
  const auto score = [](const std::string& weights) {
    const auto r = run_cli({"score", test::sample_design("l_joint"), test::sample_design("frame"), "--model", test::shipped_model(), "--json",
                            "--flow-weights", weights});
    EXPECT_EQ(r.exit_code, 5) << r.err;
    return nlohmann::json::parse(r.out)["designs"];
  };
  const auto exact = score("float32");
  for (const auto& [weights, tolerance] : {std::pair{"fp16", 0.05}, std::pair{"bf16", 0.3}}) {
    SCOPED_TRACE(weights);
    const auto compact = score(weights);
    ASSERT_EQ(compact.size(), exact.size());
    for (std::size_t i = 0; i < exact.size(); ++i) {
      EXPECT_NEAR(compact[i]["log_q"].get<double>(), exact[i]["log_q"].get<double>(), tolerance);
      EXPECT_EQ(compact[i]["feasible"], exact[i]["feasible"]);
    }
    EXPECT_NE(compact[0]["log_q"].get<double>(), exact[0]["log_q"].get<double>()) << "the 16-bit weights were not used";
  }
  EXPECT_EQ(run_cli({"score", test::sample_design("l_joint"), "--model", test::shipped_model(), "--flow-weights", "int8"}).exit_code, 2);
}

// The geometry options reach the graph that is scored: counting the floating part's 5 mm gap as a
// contact changes the design's graph, hence its log q; --verbose logs the stages.
// A design is scored with the geometry options the model's embeddings were made with (model.json
// "geometry"; the defaults for a model made before they were recorded): the same values given are
// accepted, others refused by name — by score, explain and report alike.
TEST(ScoreCommand, UsesTheModelsGeometryAndRefusesOtherOptions) {
  const auto log_q = [](const std::string& model, const std::vector<std::string>& extra) {
    std::vector<std::string> args{"score", test::sample_design("floating_part"), "--model", model, "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_cli(args);
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 3 || r.exit_code == 5) << r.err;
    return nlohmann::json::parse(r.out)["designs"][0]["log_q"].get<double>();
  };
  const double as_trained = log_q(test::shipped_model(), {});
  EXPECT_EQ(log_q(test::shipped_model(), {"--max-gap-mm", "0.5", "--radius-mm", "100", "--spacing-mm", "10"}), as_trained);
  for (const auto& [flag, value] : std::vector<std::pair<std::string, std::string>>{{"--max-gap-mm", "20"}, {"--radius-mm", "10"}, {"--spacing-mm", "50"}}) {
    expect_one_line_error(run_cli({"score", test::sample_design("floating_part"), "--model", test::shipped_model(), flag, value}),
                          flag + ": " + value + " differs from the");
  }
  test::TemporaryFolder folder;
  expect_one_line_error(run_cli({"explain", test::sample_design("floating_part"), "--model", test::shipped_model(), "--radius-mm", "10", "--out",
                                 (folder.path() / "e").string()}),
                        "--radius-mm: 10 differs from the 100 the model's embeddings were made with");
  expect_one_line_error(run_cli({"report", test::sample_design("floating_part"), "--model", test::shipped_model(), "--max-gap-mm", "5", "--out",
                                 (folder.path() / "r").string()}),
                        "--max-gap-mm: 5 differs");
  EXPECT_FALSE(std::filesystem::exists(folder.path() / "e"));
  // A model whose embeddings were made with 20 mm gaps scores with them, without being told.
  const auto copy = folder.path() / "model";
  std::filesystem::copy(test::shipped_model(), copy, std::filesystem::copy_options::recursive);
  auto doc = nlohmann::json::parse(test::read_text(copy / "model.json"));
  doc["geometry"] = {{"contact", {{"max_gap_mm", 20.0}}}};
  test::write_text(copy / "model.json", doc.dump());
  EXPECT_NE(log_q(copy.string(), {}), as_trained);
  EXPECT_EQ(log_q(copy.string(), {}), log_q(copy.string(), {"--max-gap-mm", "20"}));
  doc["geometry"] = {{"contact", {{"max_gap_mm", "wide"}}}};
  test::write_text(copy / "model.json", doc.dump());
  expect_one_line_error(run_cli({"score", test::sample_design("floating_part"), "--model", copy.string()}), "geometry.contact.max_gap_mm");

  EXPECT_EQ(run_cli({"score", test::sample_design("l_joint"), "--model", test::shipped_model(), "--max-gap-mm", "-1"}).exit_code, 2);
  const auto verbose = run_cli({"--verbose", "score", test::sample_design("frame"), "--model", test::shipped_model()});
  EXPECT_NE(verbose.err.find("read and segmented"), std::string::npos) << verbose.err;
  EXPECT_NE(verbose.err.find("model "), std::string::npos) << verbose.err;
}

TEST(ScoreCommand, BadInputIsOneLineAndExitTwo) {
  expect_one_line_error(run_cli({"score", test::sample_design("l_joint"), "--model", "/nonexistent/model"}), "model.json");
  expect_one_line_error(run_cli({"score", "/nonexistent/design", "--model", test::shipped_model()}), "/nonexistent/design");
  // A GRACE encoder folder is not a feasibility model.
  expect_one_line_error(run_cli({"score", test::sample_design("l_joint"), "--model", test::shipped_model() + "/encoder"}), "format");
  // Damaged or absurd models: a flipped byte in the weights (the checksum names the file), and a
  // flow config asking for 10^9 blocks (refused by its bound, not by exhausting memory).
  test::TemporaryFolder folder;
  const auto copy = folder.path() / "model";
  std::filesystem::copy(test::shipped_model(), copy, std::filesystem::copy_options::recursive);
  std::string weights = test::read_text(copy / "encoder" / "grace.pt");
  weights[weights.size() / 3] = static_cast<char>(weights[weights.size() / 3] ^ 1);
  test::write_text(copy / "encoder" / "grace.pt", weights);
  expect_one_line_error(run_cli({"score", test::sample_design("l_joint"), "--model", copy.string()}), "grace.pt: its bytes differ");
  std::filesystem::remove_all(copy);
  std::filesystem::copy(test::shipped_model(), copy, std::filesystem::copy_options::recursive);
  auto doc = nlohmann::json::parse(test::read_text(copy / "model.json"));
  doc.erase("files");
  test::write_text(copy / "model.json", doc.dump());
  auto flow = nlohmann::json::parse(test::read_text(copy / "flow" / "flow.json"));
  flow["config"]["blocks"] = 1000000000;
  test::write_text(copy / "flow" / "flow.json", flow.dump());
  expect_one_line_error(run_cli({"score", test::sample_design("l_joint"), "--model", copy.string()}), "flow.json: config.blocks: the flow's block count 1000000000 is over the limit of 10000 (raise it with --limit flow_blocks=1000000000)");
  // An encoder whose normalisation is one value short.
  std::filesystem::copy(test::shipped_model() + "/flow/flow.json", copy / "flow" / "flow.json", std::filesystem::copy_options::overwrite_existing);
  auto encoder = nlohmann::json::parse(test::read_text(copy / "encoder" / "model.json"));
  encoder["normalisation"]["surface"]["mean"].erase(0);
  test::write_text(copy / "encoder" / "model.json", encoder.dump());
  expect_one_line_error(run_cli({"score", test::sample_design("l_joint"), "--model", copy.string()}), "normalisation: surface: expected");
}

// Under mpirun each rank scores its block (whole encoder batches) and rank 0 prints them all: the
// output is byte for byte that of one process, in JSON and as text, with its exit code. 36 designs
// make blocks of 16 and 20 on two ranks.
TEST(ScoreCommand, OnTwoRanksGivesTheOutputOfOneProcess) {
#ifndef FEASIFLOW_WITH_MPI
  GTEST_SKIP() << "built without MPI (FEASIFLOW_MPI=OFF)";
#endif
  std::vector<std::string> args{"score", "--model", test::shipped_model()};
  for (int k = 0; k < 12; ++k) {
    for (const char* name : {"l_joint", "frame", "floating_part"}) args.push_back(test::sample_design(name));
  }
  for (const bool json : {true, false}) {
    std::vector<std::string> a = args;
    if (json) a.push_back("--json");
    const auto one = run_cli(a), two = test::run_cli_on_ranks(2, a);
    EXPECT_EQ(one.exit_code, 5) << one.err;
    EXPECT_EQ(two.exit_code, one.exit_code) << two.err;
    EXPECT_EQ(two.out, one.out);
    EXPECT_FALSE(one.out.empty());
  }
}

// A bad design in the second rank's block: rank 0 reports it, once, and every rank exits 2.
TEST(ScoreCommand, OnTwoRanksABadDesignIsReportedOnceWithExitTwo) {
#ifndef FEASIFLOW_WITH_MPI
  GTEST_SKIP() << "built without MPI (FEASIFLOW_MPI=OFF)";
#endif
  test::TemporaryFolder folder;
  test::write_text(folder.path() / "assembly.json", "{\"name\": \"broken\", \"parts\": [");
  std::vector<std::string> args{"score", "--model", test::shipped_model()};
  for (int k = 0; k < 20; ++k) args.push_back(test::sample_design("l_joint"));
  args.push_back(folder.path().string());
  const auto two = test::run_cli_on_ranks(2, args);
  EXPECT_EQ(two.exit_code, 2) << two.err;
  const std::string error = "feasiflow: error: " + (folder.path() / "assembly.json").string();
  const auto first = two.err.find(error);
  ASSERT_NE(first, std::string::npos) << two.err;
  EXPECT_EQ(two.err.find(error, first + 1), std::string::npos) << two.err;
  EXPECT_TRUE(two.out.empty()) << two.out;
}

// Commands that do not split their work refuse mpirun: every rank would write the same output.
TEST(Cli, CommandsThatDoNotSplitRefuseMpirun) {
  const auto r = test::run_cli_on_ranks(2, {"graph", test::sample_design("l_joint")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("graph does not split its work across ranks"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

}  // namespace
}  // namespace feasiflow
