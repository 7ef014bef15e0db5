#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using test::expect_one_line_error;
using test::run_cli;

std::string sample(const std::string& name) { return test::source_path("samples/data/assemblies/" + name).string(); }

TEST(Cli, HelpListsEveryCommand) {
  const auto r = run_cli({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* command : {"graph", "parts", "import-grace", "--verbose", "--quiet"}) {
    EXPECT_NE(r.out.find(command), std::string::npos) << command;
  }
  const auto g = run_cli({"graph", "--help"});
  EXPECT_EQ(g.exit_code, 0);
  EXPECT_NE(g.out.find("--format"), std::string::npos);
  EXPECT_NE(g.out.find("--max-gap-mm"), std::string::npos);
}

TEST(Cli, GraphJsonOfTheLJoint) {
  const auto r = run_cli({"graph", sample("l_joint")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["parts"].size(), 3u);
  EXPECT_EQ(doc["contacts"].size(), 3u);
}

TEST(Cli, GraphDotAndText) {
  const auto dot = run_cli({"graph", sample("frame"), "--format", "dot"});
  ASSERT_EQ(dot.exit_code, 0);
  EXPECT_EQ(dot.out.rfind("graph \"frame\"", 0), 0u);
  const auto text = run_cli({"graph", sample("frame"), "--format", "text", "--quiet"});
  ASSERT_EQ(text.exit_code, 0);
  EXPECT_NE(text.out.find("8 parts, 56 surfaces, 12 contacts"), std::string::npos) << text.out;
}

TEST(Cli, BadInputIsOneLineAndExitCodeTwo) {
  test::TemporaryFolder folder;
  expect_one_line_error(run_cli({"graph", (folder.path() / "none").string()}), "none: no such assembly folder");
  test::write_text(folder.path() / "a/assembly.json",
                   "{\"name\": \"x\", \"parts\": [{\"id\": \"p0\", \"mesh\": \"missing.obj\", \"pose\": "
                   "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}]}");
  expect_one_line_error(run_cli({"graph", (folder.path() / "a").string()}), "missing.obj: mesh of part 'p0'");
  test::write_text(folder.path() / "b/assembly.json", "{\"name\": \"x\", \"parts\": 3}");
  expect_one_line_error(run_cli({"graph", (folder.path() / "b").string()}), "parts: expected array");
  const auto usage = run_cli({"graph", sample("l_joint"), "--format", "svg"});
  EXPECT_EQ(usage.exit_code, 2);
}

TEST(Cli, PartsWritesTheCatalog) {
  test::TemporaryFolder folder;
  const auto r = run_cli({"parts", "--out", (folder.path() / "parts").string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"profile_200.obj", "profile_300.obj", "angle_bracket.obj"}) {
    EXPECT_EQ(test::read_text(folder.path() / "parts" / name), test::read_text(test::source_path("samples/data/parts") / name));
  }
}

TEST(Cli, ImportGraceWritesAssembliesThatGraphReads) {
  test::TemporaryFolder folder;
  const auto out = folder.path() / "imported";
  const auto r = run_cli({"import-grace", test::source_path("tests/geometry/grace_fixture").string(), "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto g = run_cli({"graph", (out / "a-000001").string()});
  ASSERT_EQ(g.exit_code, 0) << g.err;
  EXPECT_EQ(nlohmann::json::parse(g.out)["contacts"].size(), 3u);
  const auto doc = nlohmann::json::parse(test::read_text(out / "a-000001/assembly.json"));
  EXPECT_EQ(doc["label"]["feasible"], true);
  EXPECT_EQ(doc["label"]["sequences"].size(), 2u);
}

TEST(Cli, FailedImportWritesNothing) {
  test::TemporaryFolder folder;
  const auto raw = folder.path() / "raw";
  std::filesystem::copy(test::source_path("tests/geometry/grace_fixture"), raw, std::filesystem::copy_options::recursive);
  std::filesystem::copy(raw / "a-000001", raw / "a-000002", std::filesystem::copy_options::recursive);
  test::write_text(raw / "a-000002/solutions.csv", "Part1,Nope,Part3\n");
  const auto out = folder.path() / "imported";
  expect_one_line_error(run_cli({"import-grace", raw.string(), "--out", out.string()}), "solutions.csv: line 1");
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace feasiflow

namespace feasiflow {
namespace {

TEST(CliPlan, ExitCodesAndJson) {
  const auto feasible = test::run_cli({"plan", sample("l_joint"), "--json"});
  ASSERT_EQ(feasible.exit_code, 0) << feasible.err;
  const auto doc = nlohmann::json::parse(feasible.out);
  EXPECT_EQ(doc["feasible"], true);
  EXPECT_EQ(doc["sequences"].size(), 4u);
  EXPECT_EQ(doc["steps"][0][0]["approach"], "top");
  EXPECT_TRUE(doc.contains("reasons"));
  const auto infeasible = test::run_cli({"plan", sample("floating_part"), "--json"});
  EXPECT_EQ(infeasible.exit_code, 3);
  EXPECT_EQ(nlohmann::json::parse(infeasible.out)["reasons"]["blocked"][0][0]["constraint"], "not_connected");
  const auto unknown = test::run_cli({"plan", sample("frame"), "--budget", "3"});
  EXPECT_EQ(unknown.exit_code, 4);
}

TEST(CliPlan, BadRobotConfigIsOneLine) {
  test::TemporaryFolder folder;
  test::write_text(folder.path() / "robot.json", "{\"finger_thickness_mm\": \"thick\"}");
  expect_one_line_error(test::run_cli({"plan", sample("l_joint"), "--robot", (folder.path() / "robot.json").string()}),
                        "robot.json: finger_thickness_mm");
  test::write_text(folder.path() / "robot.json", "{\"fingers\": 2}");
  expect_one_line_error(test::run_cli({"plan", sample("l_joint"), "--robot", (folder.path() / "robot.json").string()}),
                        "fingers: unknown field");
  test::write_text(folder.path() / "robot.json", "{\"approach_directions\": [\"sideways\"]}");
  expect_one_line_error(test::run_cli({"plan", sample("l_joint"), "--robot", (folder.path() / "robot.json").string()}),
                        "approach_directions");
}

TEST(CliGenerate, WritesADataSet) {
  test::TemporaryFolder folder;
  const auto r = test::run_cli({"generate", "--parts", "5,6", "--count", "12,8", "--seed", "3", "--out",
                                (folder.path() / "data").string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string manifest = test::read_text(folder.path() / "data/manifest.csv");
  EXPECT_EQ(std::count(manifest.begin(), manifest.end(), '\n'), 21);
  const auto meta = nlohmann::json::parse(test::read_text(folder.path() / "data/dataset.json"));
  EXPECT_EQ(meta["seed"], 3);
  EXPECT_TRUE(meta.contains("robot"));
  const auto again = test::run_cli({"generate", "--parts", "5,6", "--count", "12,8", "--seed", "4", "--out",
                                    (folder.path() / "data").string()});
  EXPECT_EQ(again.exit_code, 2);
}

}  // namespace
}  // namespace feasiflow

namespace feasiflow {
namespace {

TEST(CliGrace, TrainSequenceEmbed) {
  test::TemporaryFolder folder;
  const auto data = (folder.path() / "data").string(), model = (folder.path() / "model").string();
  ASSERT_EQ(test::run_cli({"generate", "--parts", "4,5", "--count", "16", "--seed", "5", "--out", data, "--quiet"}).exit_code, 0);
  const auto trained = test::run_cli({"train-grace", "--data", data, "--out", model, "--epochs", "2", "--hidden", "16"});
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  EXPECT_NE(trained.err.find("val step accuracy"), std::string::npos);
  const auto meta = nlohmann::json::parse(test::read_text(folder.path() / "model/model.json"));
  EXPECT_EQ(meta["config"]["hidden"], 16);
  EXPECT_EQ(meta["training"]["history"].size(), 2u);

  const auto sequenced = test::run_cli({"sequence", sample("l_joint"), "--model", model, "--json", "--threshold", "0"});
  ASSERT_EQ(sequenced.exit_code, 0) << sequenced.err;
  const auto s = nlohmann::json::parse(sequenced.out);
  EXPECT_EQ(s[0]["assembly"], "l_joint");
  EXPECT_EQ(s[0]["sequences"].size(), 6u);  // threshold 0: every order of 3 parts

  const auto csv = folder.path() / "e.csv";
  ASSERT_EQ(test::run_cli({"embed", "--data", data, "--model", model, "--out", csv.string(), "--quiet"}).exit_code, 0);
  const std::string text = test::read_text(csv);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 33);
  EXPECT_EQ(text.rfind("id,n_parts,feasible,split,e0,", 0), 0u);
  const auto npy = folder.path() / "e.npy";
  ASSERT_EQ(test::run_cli({"embed", "--data", data, "--model", model, "--out", npy.string(), "--split", "test", "--quiet"}).exit_code, 0);
  const std::string binary = test::read_text(npy);
  EXPECT_EQ(binary.substr(0, 6), "\x93NUMPY");
  const std::string ids = test::read_text(npy.string() + ".ids.csv");
  const auto rows = std::count(ids.begin(), ids.end(), '\n') - 1;
  EXPECT_NE(binary.find("'shape': (" + std::to_string(rows) + ", 16)"), std::string::npos);
  const auto header_length = static_cast<unsigned char>(binary[8]) + 256 * static_cast<unsigned char>(binary[9]);
  EXPECT_EQ(binary.size(), 10 + header_length + rows * 16 * sizeof(double));

  expect_one_line_error(test::run_cli({"sequence", sample("l_joint"), "--model", folder.path().string()}), "model.json");
}

}  // namespace
}  // namespace feasiflow
