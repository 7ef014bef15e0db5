#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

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
  const auto doc = nlohmann::json::parse(feasible.out);
  EXPECT_EQ(doc["feasible"], true);
  EXPECT_EQ(doc["sequences"].size(), 4u);
  EXPECT_EQ(doc["steps"][0][0]["approach"], "top");
  EXPECT_TRUE(doc.contains("reasons"));
  const auto infeasible = test::run_cli({"plan", test::sample_design("floating_part"), "--json"});
  EXPECT_EQ(infeasible.exit_code, 3);
  EXPECT_EQ(nlohmann::json::parse(infeasible.out)["reasons"]["blocked"][0][0]["constraint"], "not_connected");
  const auto unknown = test::run_cli({"plan", test::sample_design("frame"), "--budget", "3"});
  EXPECT_EQ(unknown.exit_code, 4);
}

// Every budget gives a verdict, never a crash: a budget spent while the sequences of a feasible
// design are listed only cuts the list short (the frame aborted at 400 and 500), and at most the
// budget's states are searched.
TEST(CliPlan, EveryBudgetGivesAVerdictOnEverySampleDesign) {
  for (const char* design : {"frame", "l_joint", "five_parts_buildable", "six_parts_blocked"}) {
    const auto full = test::run_cli({"plan", test::sample_design(design), "--json"});
    ASSERT_TRUE(full.exit_code == 0 || full.exit_code == 3) << design << full.err;
    const std::string verdict = nlohmann::json::parse(full.out)["status"];
    for (const char* budget : {"1", "8", "50", "300", "400", "500", "600", "5000"}) {
      const auto r = test::run_cli({"plan", test::sample_design(design), "--json", "--budget", budget});
      ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3 || r.exit_code == 4) << design << " " << budget << ": " << r.exit_code << r.err;
      const auto doc = nlohmann::json::parse(r.out);
      EXPECT_LE(doc["states_visited"].get<long>(), std::stol(budget)) << design << " " << budget;
      if (r.exit_code != 4) {
        EXPECT_EQ(doc["status"], verdict) << design << " " << budget;
      }
      if (doc["sequences_truncated"] == false && verdict == "feasible" && r.exit_code == 0) {
        EXPECT_EQ(doc["sequences"].size(), nlohmann::json::parse(full.out)["sequences"].size()) << design << " " << budget;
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
