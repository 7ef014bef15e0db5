// Every machine-readable output of the CLI against the schema of docs/formats.md: its name and
// version, and for each design the same keys for the same things — the design's name and path, a
// verdict that is true, false or null, and a status saying which.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <set>
#include <string>

#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using test::run_cli;

void expect_schema(const nlohmann::json& doc, const std::string& kind) {
  ASSERT_TRUE(doc.is_object()) << kind;
  EXPECT_EQ(doc.value("schema", ""), "feasiflow." + kind);
  EXPECT_EQ(doc.value("schema_version", 0), 1) << kind;
}

// A design's entry: its name and path, the verdict and the status that says why.
void expect_design(const nlohmann::json& d, const std::set<std::string>& statuses, const std::string& kind) {
  EXPECT_TRUE(d.contains("design") && d["design"].is_string()) << kind << ": " << d.dump().substr(0, 200);
  EXPECT_TRUE(d.contains("path") && d["path"].is_string()) << kind;
  ASSERT_TRUE(d.contains("status") && d["status"].is_string()) << kind;
  EXPECT_EQ(statuses.count(d["status"].get<std::string>()), 1u) << kind << ": " << d["status"];
  ASSERT_TRUE(d.contains("feasible")) << kind;
  const std::string status = d["status"];
  if (status == "feasible") EXPECT_EQ(d["feasible"], true) << kind;
  else if (status == "infeasible") EXPECT_EQ(d["feasible"], false) << kind;
  else EXPECT_TRUE(d["feasible"].is_null()) << kind << ": " << status;
}

TEST(OutputSchema, EveryCommandsJsonNamesItsSchemaAndUsesTheSameKeys) {
  test::TemporaryFolder folder;
  const std::vector<std::string> designs{test::sample_design("five_parts_buildable"), test::sample_design("floating_part"),
                                         test::sample_design("frame")};
  const std::string model = test::shipped_model();

  std::vector<std::string> score{"score", "--model", model, "--json", "--quiet"};
  score.insert(score.end(), designs.begin(), designs.end());
  const auto scored = nlohmann::json::parse(run_cli(score).out);
  expect_schema(scored, "score");
  ASSERT_EQ(scored["designs"].size(), designs.size());
  for (const auto& d : scored["designs"]) expect_design(d, {"feasible", "infeasible", "out_of_domain"}, "score");

  std::vector<std::string> plan{"plan", "--json", "--budget", "50"};
  plan.insert(plan.end(), designs.begin(), designs.end());
  const auto planned = nlohmann::json::parse(run_cli(plan).out);
  expect_schema(planned, "plan");
  ASSERT_EQ(planned["designs"].size(), designs.size());
  std::set<std::string> plan_statuses;
  for (const auto& d : planned["designs"]) {
    expect_design(d, {"feasible", "infeasible", "unknown"}, "plan");
    plan_statuses.insert(d["status"]);
  }
  EXPECT_EQ(plan_statuses.size(), 3u) << "the budget gives each verdict once";
  for (std::size_t i = 0; i < designs.size(); ++i) {
    EXPECT_EQ(planned["designs"][i]["design"], scored["designs"][i]["design"]);
    EXPECT_EQ(planned["designs"][i]["path"], scored["designs"][i]["path"]);
  }

  const auto sequenced = nlohmann::json::parse(run_cli({"sequence", designs[0], "--model", model + "/encoder", "--json"}).out);
  expect_schema(sequenced, "sequence");
  EXPECT_EQ(sequenced["designs"][0]["design"], "five_parts_buildable");
  expect_schema(nlohmann::json::parse(run_cli({"graph", designs[0], "--format", "json"}).out), "graph");

  const auto explain_out = folder.path() / "explain";
  ASSERT_EQ(run_cli({"explain", designs[1], "--model", model, "--out", explain_out.string(), "--quiet"}).exit_code, 0);
  const auto map = nlohmann::json::parse(test::read_text(explain_out / "gradient_map.json"));
  expect_schema(map, "gradient_map");
  EXPECT_EQ(map["design"], "floating_part");
  EXPECT_EQ(map["path"], designs[1]);

  const auto report_out = folder.path() / "report";
  std::vector<std::string> report{"report", "--model", model, "--out", report_out.string(), "--no-counterfactuals", "--quiet"};
  report.insert(report.end(), designs.begin(), designs.end());
  ASSERT_EQ(run_cli(report).exit_code, 0);
  const auto summary = nlohmann::json::parse(test::read_text(report_out / "summary.json"));
  expect_schema(summary, "report_summary");
  ASSERT_EQ(summary["designs"].size(), designs.size());
  for (std::size_t i = 0; i < designs.size(); ++i) {
    expect_design(summary["designs"][i], {"feasible", "infeasible", "out_of_domain"}, "report_summary");
    EXPECT_EQ(summary["designs"][i]["feasible"], scored["designs"][i]["feasible"]);
    EXPECT_EQ(summary["designs"][i]["status"], scored["designs"][i]["status"]);
  }

  const std::string data = (folder.path() / "data").string();
  ASSERT_EQ(run_cli({"generate", "--parts", "5", "--count", "24", "--seed", "5", "--out", data, "--quiet"}).exit_code, 0);
  expect_schema(nlohmann::json::parse(test::read_text(data + "/difficulty.json")), "difficulty");
  const std::string evaluated = (folder.path() / "evaluate").string();
  ASSERT_EQ(run_cli({"evaluate", "--data", data, "--model", model, "--near-misses", "0", "--out", evaluated, "--quiet"}).exit_code, 0);
  expect_schema(nlohmann::json::parse(test::read_text(evaluated + "/results.json")), "evaluation");
  const std::string analysed = (folder.path() / "analyse").string();
  ASSERT_EQ(run_cli({"analyse", "--data", data, "--model", model, "--iterations", "250", "--out", analysed, "--quiet"}).exit_code, 0);
  for (const char* kind : {"ablation", "tsne", "similarity"}) {
    expect_schema(nlohmann::json::parse(test::read_text(analysed + "/" + kind + ".json")), kind);
  }
}

}  // namespace
}  // namespace feasiflow
