// The flow commands end to end with the model shipped in samples/data/model (made by
// scripts/train-shipped-model: the paper-size `feasiflow experiment table1`).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "analysis/metrics/roc.h"
#include "analysis/model/feasibility_model.h"
#include "common/file_checksum.h"
#include "common/input_error.h"
#include "graph/encoder/grace_model.h"
#include "graph/grace_features.h"
#include "samples/catalog/part_catalog.h"
#include "samples/generator/assembly_generator.h"
#include "samples/dataset/dataset_reading.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using test::expect_one_line_error;
using test::run_cli;


TEST(FeasibilityModel, SaveAndLoadGiveIdenticalScores) {
  test::TemporaryFolder folder;
  const analysis::FeasibilityModel model = analysis::FeasibilityModel::load(test::shipped_model());
  model.save(folder.path() / "copy");
  const analysis::FeasibilityModel copy = analysis::FeasibilityModel::load(folder.path() / "copy");
  const auto loaded = samples::load_assembly_paths({test::sample_design("l_joint"), test::sample_design("frame")});
  std::vector<graph::GraceGraph> graphs{loaded[0].graph, loaded[1].graph};
  const auto a = model.score(graphs, {"l_joint", "frame"}), b = copy.score(graphs, {"l_joint", "frame"});
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].log_q, b[i].log_q);
    EXPECT_EQ(a[i].feasible, b[i].feasible);
  }
  EXPECT_EQ(copy.delta, model.delta);
  EXPECT_EQ(copy.domain.has_value(), model.domain.has_value());
  // The geometry options round-trip (the shipped model, made before they were recorded, has the
  // defaults).
  EXPECT_EQ(model.geometry.distance.radius_mm, geometry::GeometryOptions().distance.radius_mm);
  analysis::FeasibilityModel wide = analysis::FeasibilityModel::load(test::shipped_model());
  wide.geometry.contact.max_gap_mm = 3.0;
  wide.geometry.distance.sample_spacing_mm = 7.5;
  wide.save(folder.path() / "wide");
  const analysis::FeasibilityModel wide_copy = analysis::FeasibilityModel::load(folder.path() / "wide");
  EXPECT_EQ(wide_copy.geometry.contact.max_gap_mm, 3.0);
  EXPECT_EQ(wide_copy.geometry.distance.sample_spacing_mm, 7.5);
  EXPECT_EQ(wide_copy.geometry.contact.max_angle_deg, geometry::ContactOptions().max_angle_deg);
}

// A design's embedding and log q are properties of the design, not of how its file lists or names
// the parts: on generated designs of every part count the generator makes (1 to 12), the parts
// reversed and rotated and renamed give the same 94 values and log q within 1e-5 relative.
TEST(FeasibilityModel, ScoresDoNotDependOnThePartsOrderOrNames) {
  test::TemporaryFolder folder;
  samples::write_part_catalog(folder.path() / "parts");
  const analysis::FeasibilityModel model = analysis::FeasibilityModel::load(test::shipped_model());
  geometry::SegmentedMeshCache cache;
  std::vector<graph::GraceGraph> as_written, reordered;
  for (int n = 1; n <= 12; ++n) {
    for (std::uint64_t seed : {1u, 2u}) {
      geometry::Assembly a = samples::generate_assembly(n, seed, "g", "../parts");
      for (auto& p : a.parts) p.mesh_file = folder.path() / "parts" / samples::catalog_mesh_file_name(p.type);
      geometry::Assembly b = a;
      std::reverse(b.parts.begin(), b.parts.end());
      std::rotate(b.parts.begin(), b.parts.begin() + n / 2, b.parts.end());
      for (std::size_t i = 0; i < b.parts.size(); ++i) b.parts[i].id = "renamed_" + std::to_string(b.parts.size() - i);
      as_written.push_back(graph::grace_graph_of_assembly(a, cache));
      reordered.push_back(graph::grace_graph_of_assembly(b, cache));
    }
  }
  const Eigen::MatrixXd ea = model.embed(as_written), eb = model.embed(reordered);
  const std::vector<std::string> ids(as_written.size(), "g");
  const auto sa = model.score(as_written, ids), sb = model.score(reordered, ids);
  for (Eigen::Index r = 0; r < ea.rows(); ++r) {
    const int n = 1 + static_cast<int>(r) / 2;
    EXPECT_LE((ea.row(r) - eb.row(r)).cwiseAbs().maxCoeff(), 1e-5 * std::max(1.0, ea.row(r).cwiseAbs().maxCoeff())) << n << " parts";
    EXPECT_LE(std::abs(sa[r].log_q - sb[r].log_q), 1e-5 * std::max(1.0, std::abs(sa[r].log_q))) << n << " parts";
  }
}

// A save replaces an earlier model whole (no file of it survives) and refuses a folder of other
// files; model.json records a checksum of every weight file, so that a flipped byte or an edited
// flow config is refused by name instead of loading as a different model.
TEST(FeasibilityModel, SavesWholeAndRefusesChangedWeights) {
  test::TemporaryFolder folder;
  const analysis::FeasibilityModel model = analysis::FeasibilityModel::load(test::shipped_model());
  const auto copy = folder.path() / "copy";
  model.save(copy);
  test::write_text(copy / "flow" / "stale.txt", "from an earlier model");
  model.save(copy);
  EXPECT_FALSE(std::filesystem::exists(copy / "flow" / "stale.txt"));
  EXPECT_FALSE(std::filesystem::exists(folder.path() / ".copy.partial"));
  const auto files = nlohmann::json::parse(test::read_text(copy / "model.json"))["files"];
  EXPECT_EQ(files.size(), 4u);  // encoder/grace.pt, encoder/model.json, flow/flow.json, flow/flow.pt
  EXPECT_NO_THROW(analysis::FeasibilityModel::load(copy));

  test::write_text(folder.path() / "mine" / "notes.txt", "my own files");
  EXPECT_THROW(model.save(folder.path() / "mine"), common::InputError);
  EXPECT_TRUE(std::filesystem::exists(folder.path() / "mine" / "notes.txt"));

  const auto expect_refused = [&](const std::string& name) {
    try {
      analysis::FeasibilityModel::load(copy);
      ADD_FAILURE() << "a changed " << name << " was loaded";
    } catch (const common::InputError& e) {
      EXPECT_EQ(e.file(), (copy / name).string());
    }
  };
  std::string weights = test::read_text(copy / "flow" / "flow.pt");
  weights[weights.size() / 2] = static_cast<char>(weights[weights.size() / 2] ^ 0x40);
  test::write_text(copy / "flow" / "flow.pt", weights);
  expect_refused("flow/flow.pt");
  model.save(copy);
  auto config = nlohmann::json::parse(test::read_text(copy / "flow" / "flow.json"));
  config["config"]["blocks"] = config["config"]["blocks"].get<int>() + 1;
  test::write_text(copy / "flow" / "flow.json", config.dump());
  expect_refused("flow/flow.json");
}

// A model scored by its near-miss ratio: the verdict is the ratio against δ (Youden's J on val's
// ratios), log q and its terms are still the flow's, the gradient is the ratio's; it saves the
// ratio beside the weights under a checksum and loads to the same scores.
TEST(FeasibilityModel, ANearMissRatioModelScoresByItsRatioAndSavesIt) {
  test::TemporaryFolder folder;
  analysis::FeasibilityModel model = analysis::FeasibilityModel::load(test::shipped_model());
  const auto d = static_cast<Eigen::Index>(model.encoder.embedding_dim());
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd train(300, d), background(400, d), val(60, d);
  std::vector<bool> val_feasible;
  for (Eigen::Index i = 0; i < train.size(); ++i) train(i) = n(rng);
  for (Eigen::Index i = 0; i < background.size(); ++i) background(i) = n(rng) + 0.3;
  for (Eigen::Index r = 0; r < val.rows(); ++r) {
    val_feasible.push_back(r % 2 == 0);
    for (Eigen::Index c = 0; c < d; ++c) val(r, c) = n(rng) + (r % 2 == 0 ? 0.0 : 0.3);
  }
  analysis::use_near_miss_ratio(model, train, background, val, val_feasible);
  ASSERT_TRUE(model.near_miss_ratio.has_value());
  EXPECT_EQ(model.score_name(), "near-miss ratio");
  EXPECT_GT(model.near_miss_ratio->val_auroc(), 0.8);
  EXPECT_EQ(model.report["score"]["near_miss_designs"].get<int>(), 400);
  EXPECT_EQ(model.delta, model.report["delta"]["value"].get<double>());

  const auto loaded = samples::load_assembly_paths({test::sample_design("l_joint"), test::sample_design("frame")});
  const std::vector<graph::GraceGraph> graphs{loaded[0].graph, loaded[1].graph};
  const Eigen::MatrixXd x = model.embed(graphs);
  const Eigen::VectorXd ratio = model.near_miss_ratio->score(x), log_q = model.flow.score(x).log_q;
  const auto scores = model.score(graphs, {"l_joint", "frame"});
  for (std::size_t i = 0; i < scores.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    EXPECT_EQ(scores[i].score, ratio(r));
    EXPECT_EQ(scores[i].log_q, log_q(r));
    EXPECT_EQ(scores[i].feasible, ratio(r) >= model.delta);
  }
  EXPECT_EQ(model.feasibility_score(x), ratio);
  EXPECT_EQ(model.feasibility_score_gradient(x), model.near_miss_ratio->gradient(x));
  EXPECT_NE(analysis::score_text(scores[0], model.score_kind(), model.score_name(), model.delta).find("near-miss ratio "), std::string::npos);

  const auto copy = folder.path() / "ratio_model";
  model.save(copy);
  const auto doc = nlohmann::json::parse(test::read_text(copy / "model.json"));
  EXPECT_EQ(doc["score"], "near_miss_ratio");
  EXPECT_EQ(doc["files"].size(), 5u);
  const analysis::FeasibilityModel again = analysis::FeasibilityModel::load(copy);
  ASSERT_TRUE(again.near_miss_ratio.has_value());
  const auto rescored = again.score(graphs, {"l_joint", "frame"});
  for (std::size_t i = 0; i < scores.size(); ++i) EXPECT_EQ(rescored[i].score, scores[i].score);

  std::string bytes = test::read_text(copy / "near_miss_ratio.json");
  bytes[bytes.size() / 2] = bytes[bytes.size() / 2] == '1' ? '2' : '1';
  test::write_text(copy / "near_miss_ratio.json", bytes);
  try {
    analysis::FeasibilityModel::load(copy);
    ADD_FAILURE() << "a changed near-miss ratio was loaded";
  } catch (const common::InputError& e) {
    EXPECT_EQ(e.file(), (copy / "near_miss_ratio.json").string());
  }
  // A ratio of another dimension than the encoder's embedding (its checksum made to match).
  Eigen::MatrixXd small(3, 2);
  small << 0, 0, 1, 0, 0, 1;
  test::write_text(copy / "near_miss_ratio.json", analysis::GaussianLikelihoodRatio::fit(small, small, 0.1).to_json().dump());
  auto resummed = doc;
  resummed["files"]["near_miss_ratio.json"] = common::file_checksum(copy / "near_miss_ratio.json");
  test::write_text(copy / "model.json", resummed.dump());
  try {
    analysis::FeasibilityModel::load(copy);
    ADD_FAILURE() << "a ratio of the wrong dimension was loaded";
  } catch (const common::InputError& e) {
    EXPECT_EQ(e.field(), "feasible.mean");
  }
  model.save(copy);
  auto edited = doc;
  edited["score"] = "typicality";
  test::write_text(copy / "model.json", edited.dump());
  try {
    analysis::FeasibilityModel::load(copy);
    ADD_FAILURE() << "an unknown score was loaded";
  } catch (const common::InputError& e) {
    EXPECT_EQ(e.field(), "score");
  }
}

}  // namespace
}  // namespace feasiflow
