#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>

#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using test::expect_one_line_error;
using test::run_cli;


}  // namespace
}  // namespace feasiflow

namespace feasiflow {
namespace {

TEST(CliPlan, ExitCodesAndJson) {
  const auto feasible = test::run_cli({"plan", test::sample_design("l_joint"), "--json"});
  ASSERT_EQ(feasible.exit_code, 0) << feasible.err;
  const auto out = nlohmann::json::parse(feasible.out);
  EXPECT_EQ(out["schema"], "feasiflow.plan");
  ASSERT_EQ(out["designs"].size(), 1u);
  const auto& doc = out["designs"][0];
  EXPECT_EQ(doc["design"], "l_joint");
  EXPECT_EQ(doc["path"], test::sample_design("l_joint"));
  EXPECT_EQ(doc["feasible"], true);
  EXPECT_EQ(doc["sequences"].size(), 4u);
  EXPECT_EQ(doc["steps"][0][0]["approach"], "top");
  EXPECT_TRUE(doc.contains("reasons"));
  const auto infeasible = test::run_cli({"plan", test::sample_design("floating_part"), "--json"});
  EXPECT_EQ(infeasible.exit_code, 3);
  EXPECT_EQ(nlohmann::json::parse(infeasible.out)["designs"][0]["reasons"]["blocked"][0][0]["constraint"], "not_connected");
  const auto unknown = test::run_cli({"plan", test::sample_design("frame"), "--budget", "3"});
  EXPECT_EQ(unknown.exit_code, 4);
  const auto unknown_json = nlohmann::json::parse(test::run_cli({"plan", test::sample_design("frame"), "--budget", "3", "--json"}).out);
  EXPECT_TRUE(unknown_json["designs"][0]["feasible"].is_null());
  EXPECT_EQ(unknown_json["designs"][0]["status"], "unknown");
}

// Several designs in one run, like score: each its verdict in order, the exit code the worst
// (infeasible over unknown over feasible); two of one name told apart by their paths.
TEST(CliPlan, TakesManyDesigns) {
  const auto r = test::run_cli({"plan", test::sample_design("l_joint"), test::sample_design("floating_part"), test::sample_design("frame"),
                                "--budget", "50", "--json"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  const auto doc = nlohmann::json::parse(r.out)["designs"];
  ASSERT_EQ(doc.size(), 3u);
  EXPECT_EQ(doc[1]["design"], "floating_part");
  EXPECT_EQ(doc[1]["status"], "infeasible");
  EXPECT_EQ(doc[2]["status"], "unknown");
  EXPECT_EQ(test::run_cli({"plan", test::sample_design("l_joint"), test::sample_design("frame"), "--budget", "50"}).exit_code, 4);
  test::TemporaryFolder folder;
  std::filesystem::copy(test::source_path("samples/data/parts"), folder.path() / "parts", std::filesystem::copy_options::recursive);
  auto design = nlohmann::json::parse(test::read_text(test::source_path("samples/data/assemblies/l_joint/assembly.json")));
  test::write_text(folder.path() / "a/copy/assembly.json", design.dump());
  const auto text = test::run_cli({"plan", test::sample_design("l_joint"), (folder.path() / "a/copy").string()});
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("l_joint (" + (folder.path() / "a/copy").string() + "): feasible"), std::string::npos) << text.out;
  expect_one_line_error(test::run_cli({"plan", test::sample_design("l_joint"), (folder.path() / "none").string()}), "none");
}

// Every budget gives a verdict, never a crash: a budget spent while the sequences of a feasible
// design are listed only cuts the list short (the frame aborted at 400 and 500), and at most the
// budget's states are searched.
TEST(CliPlan, EveryBudgetGivesAVerdictOnEverySampleDesign) {
  for (const char* design : {"frame", "l_joint", "five_parts_buildable", "six_parts_blocked"}) {
    const auto full = test::run_cli({"plan", test::sample_design(design), "--json"});
    ASSERT_TRUE(full.exit_code == 0 || full.exit_code == 3) << design << full.err;
    const std::string verdict = nlohmann::json::parse(full.out)["designs"][0]["status"];
    for (const char* budget : {"1", "8", "50", "300", "400", "500", "600", "5000"}) {
      const auto r = test::run_cli({"plan", test::sample_design(design), "--json", "--budget", budget});
      ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3 || r.exit_code == 4) << design << " " << budget << ": " << r.exit_code << r.err;
      const auto doc = nlohmann::json::parse(r.out)["designs"][0];
      EXPECT_LE(doc["states_visited"].get<long>(), std::stol(budget)) << design << " " << budget;
      if (r.exit_code != 4) {
        EXPECT_EQ(doc["status"], verdict) << design << " " << budget;
      }
      if (doc["sequences_truncated"] == false && verdict == "feasible" && r.exit_code == 0) {
        EXPECT_EQ(doc["sequences"].size(), nlohmann::json::parse(full.out)["designs"][0]["sequences"].size()) << design << " " << budget;
      }
    }
  }
}

TEST(CliPlan, BadRobotConfigIsOneLine) {
  test::TemporaryFolder folder;
  test::write_text(folder.path() / "robot.json", "{\"finger_thickness_mm\": \"thick\"}");
  expect_one_line_error(test::run_cli({"plan", test::sample_design("l_joint"), "--robot", (folder.path() / "robot.json").string()}),
                        "robot.json: finger_thickness_mm");
  test::write_text(folder.path() / "robot.json", "{\"fingers\": 2}");
  expect_one_line_error(test::run_cli({"plan", test::sample_design("l_joint"), "--robot", (folder.path() / "robot.json").string()}),
                        "fingers: unknown field");
  test::write_text(folder.path() / "robot.json", "{\"approach_directions\": [\"sideways\"]}");
  expect_one_line_error(test::run_cli({"plan", test::sample_design("l_joint"), "--robot", (folder.path() / "robot.json").string()}),
                        "approach_directions");
  // Absurd values are refused by name: an integer that wraps around an int, fingers 1e308 mm wide,
  // a tolerance that is no number.
  for (const auto& [text, field] : std::vector<std::pair<std::string, std::string>>{
           {"{\"holding_limit\": 4294967297}", "holding_limit: must be an integer in [0, 64]"},
           {"{\"state_budget\": -3}", "state_budget: must be an integer in [1, 1000000000]"},
           {"{\"finger_width_mm\": 1e308}", "finger_width_mm: must be in [0, 10000]"}}) {
    test::write_text(folder.path() / "robot.json", text);
    expect_one_line_error(test::run_cli({"plan", test::sample_design("l_joint"), "--robot", (folder.path() / "robot.json").string()}), field);
  }
}

}  // namespace
}  // namespace feasiflow
