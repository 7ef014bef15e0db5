// The explain command on the shipped sample designs with the shipped small model.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>

#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

TEST(ExplainCommand, WritesTheMapAndALoadableCounterfactual) {
  test::TemporaryFolder folder;
  const auto r = test::run_cli({"explain", test::source_path("samples/data/assemblies/floating_part").string(), "--model",
                                test::shipped_model(), "--out", folder.path().string(), "--plan", "--counterfactual"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("not_connected"), std::string::npos) << r.out;
  const auto doc = nlohmann::json::parse(test::read_text(folder.path() / "gradient_map.json"));
  EXPECT_EQ(doc["parts"].size(), 4u);
  EXPECT_TRUE(doc.contains("diagnosis"));
  // The search always ends on a design (the best it scored); the planner's verdict on the written
  // copy is the one the map records.
  ASSERT_TRUE(doc["counterfactual"].contains("assembly")) << doc["counterfactual"].dump();
  const auto plan = test::run_cli({"plan", (folder.path() / "counterfactual").string()});
  ASSERT_TRUE(plan.exit_code == 0 || plan.exit_code == 3) << plan.err;
  EXPECT_EQ(plan.exit_code == 0, doc["counterfactual"]["verified"].get<bool>());
  EXPECT_EQ(plan.exit_code == 0 ? "feasible" : "infeasible", doc["counterfactual"]["planner"].get<std::string>());
}

// A design that fails after its files were read (a mesh missing) leaves no output folder.
TEST(ExplainCommand, AFailingDesignLeavesNoOutput) {
  test::TemporaryFolder folder;
  test::write_text(folder.path() / "a/assembly.json",
                   "{\"name\": \"x\", \"parts\": [{\"id\": \"p0\", \"mesh\": \"missing.obj\", \"pose\": "
                   "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}]}");
  const std::string out = (folder.path() / "out").string();
  test::expect_one_line_error(test::run_cli({"explain", (folder.path() / "a").string(), "--model", test::shipped_model(), "--out", out}),
                              "missing.obj");
  EXPECT_FALSE(std::filesystem::exists(out));
  for (const auto& entry : std::filesystem::directory_iterator(folder.path())) EXPECT_EQ(entry.path().filename(), "a");
}

TEST(ExplainCommand, KeepsTheCounterfactualWithinTheGivenBudget) {
  test::TemporaryFolder folder;
  const auto r = test::run_cli({"explain", test::source_path("samples/data/assemblies/floating_part").string(), "--model",
                                test::shipped_model(), "--out", folder.path().string(), "--counterfactual",
                                "--max-displacement", "25", "--planner-runs", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto c = nlohmann::json::parse(test::read_text(folder.path() / "gradient_map.json"))["counterfactual"];
  EXPECT_LE(c["total_mm"].get<double>(), 25.0 + 1e-9);
  EXPECT_LE(c["planner_runs"].get<int>(), 2);
  EXPECT_GE(c["planner_runs"].get<int>(), 1);
  const auto bad = test::run_cli({"explain", test::source_path("samples/data/assemblies/floating_part").string(), "--model",
                                  test::shipped_model(), "--out", (folder.path() / "bad").string(), "--counterfactual",
                                  "--planner-runs", "0"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(folder.path() / "bad"));
}

}  // namespace
}  // namespace feasiflow
