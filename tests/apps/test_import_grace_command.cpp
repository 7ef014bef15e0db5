#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using test::expect_one_line_error;
using test::run_cli;


TEST(Cli, ImportGraceWritesAssembliesThatGraphReads) {
  test::TemporaryFolder folder;
  const auto out = folder.path() / "imported";
  const auto r = run_cli({"import-grace", test::source_path("tests/samples/dataset/grace_fixture").string(), "--out", out.string()});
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
  std::filesystem::copy(test::source_path("tests/samples/dataset/grace_fixture"), raw, std::filesystem::copy_options::recursive);
  std::filesystem::copy(raw / "a-000001", raw / "a-000002", std::filesystem::copy_options::recursive);
  test::write_text(raw / "a-000002/solutions.csv", "Part1,Nope,Part3\n");
  const auto out = folder.path() / "imported";
  expect_one_line_error(run_cli({"import-grace", raw.string(), "--out", out.string()}), "solutions.csv: line 1");
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace feasiflow
