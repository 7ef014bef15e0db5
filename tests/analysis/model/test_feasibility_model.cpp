// The flow commands end to end with the small model shipped in samples/data/model (made by
// scripts/train-small-model: `feasiflow experiment table1 --small`).
#include <gtest/gtest.h>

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
}

}  // namespace
}  // namespace feasiflow
