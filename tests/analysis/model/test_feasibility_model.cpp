// The flow commands end to end with the model shipped in samples/data/model (made by
// scripts/train-shipped-model: the paper-size `feasiflow experiment table1`).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "analysis/metrics/roc.h"
#include "analysis/model/feasibility_model.h"
#include "common/input_error.h"
#include "graph/encoder/grace_model.h"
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

}  // namespace
}  // namespace feasiflow
