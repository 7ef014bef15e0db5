#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>

#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using test::expect_one_line_error;
using test::run_cli;


TEST(Cli, PartsWritesTheCatalog) {
  test::TemporaryFolder folder;
  const auto r = run_cli({"parts", "--out", (folder.path() / "parts").string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"profile_200.obj", "profile_300.obj", "angle_bracket.obj"}) {
    EXPECT_EQ(test::read_text(folder.path() / "parts" / name), test::read_text(test::source_path("samples/data/parts") / name));
  }
}

// A folder that holds other files is refused (nothing written); the command's own earlier output is
// replaced; --update rewrites a catalog's files among others.
TEST(Cli, PartsRefusesAFolderOfOtherFilesAndUpdatesOnlyWhenAsked) {
  test::TemporaryFolder folder;
  const auto out = folder.path() / "mine";
  test::write_text(out / "notes.txt", "mine");
  expect_one_line_error(run_cli({"parts", "--out", out.string()}), "holds files that are no feasiflow parts catalog");
  EXPECT_FALSE(std::filesystem::exists(out / "catalog.json"));
  EXPECT_EQ(test::read_text(out / "notes.txt"), "mine");
  expect_one_line_error(run_cli({"parts", "--update", "--out", out.string()}), "holds no catalog.json");

  const auto again = folder.path() / "catalog";
  ASSERT_EQ(run_cli({"parts", "--out", again.string(), "--quiet"}).exit_code, 0);
  ASSERT_EQ(run_cli({"parts", "--out", again.string(), "--quiet"}).exit_code, 0);
  EXPECT_TRUE(std::filesystem::exists(again / "profile_200.obj"));
  test::write_text(again / "robot.json", "{}");
  test::write_text(again / "profile_200.obj", "stale");
  expect_one_line_error(run_cli({"parts", "--out", again.string()}), "holds robot.json, which is no file of the catalog");
  ASSERT_EQ(run_cli({"parts", "--update", "--out", again.string(), "--quiet"}).exit_code, 0);
  EXPECT_EQ(test::read_text(again / "robot.json"), "{}");
  EXPECT_EQ(test::read_text(again / "profile_200.obj"), test::read_text(test::source_path("samples/data/parts/profile_200.obj")));
}

}  // namespace
}  // namespace feasiflow
