#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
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

// parts check measures a catalog and tries designs of it: a shipped one is usable; one whose meshes
// are in metres is refused, naming the type and saying why.
TEST(Cli, PartsCheckTellsAUsableCatalogFromOneInMetres) {
  const auto good = run_cli({"parts", "check", test::source_path("samples/data/catalogs/flat-pack/catalog.json").string(), "--designs", "3"});
  EXPECT_EQ(good.exit_code, 0) << good.err;
  EXPECT_NE(good.out.find("side_panel_400       member     400 × 18 × 200 mm"), std::string::npos) << good.out;
  EXPECT_NE(good.out.find("designs of 5 parts: 3 of 3 composed, 3 of them hold together"), std::string::npos) << good.out;
  EXPECT_NE(good.out.find("usable"), std::string::npos);

  test::TemporaryFolder folder;
  test::export_mesh(test::box_mesh({0, 0, 0}, {0.4, 0.018, 0.2}), folder.path() / "panel.obj", "obj");
  test::export_mesh(test::box_mesh({0, 0, 0}, {0.03, 0.03, 0.03}), folder.path() / "block.obj", "obj");
  test::write_text(folder.path() / "catalog.json", R"({"format": "feasiflow-catalog", "format_version": 1, "name": "mine", "grid_mm": 50,
    "types": [{"name": "panel", "mesh": "panel.obj", "role": "member"}, {"name": "block", "mesh": "block.obj", "role": "connector"}]})");
  const auto bad = run_cli({"parts", "check", (folder.path() / "catalog.json").string(), "--parts", "3", "--designs", "2"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.out.find("problem: panel: 0.4 mm at its longest — its mesh is not in millimetres (metres?"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("no design of 3 parts composes"), std::string::npos) << bad.out;
  EXPECT_NE(bad.err.find("catalog.json: panel: 0.4 mm at its longest"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  expect_one_line_error(run_cli({"parts", "check", (folder.path() / "none.json").string()}), "none.json");
  // Said in the catalog, the same meshes are measured in metres: 400 mm panels.
  test::write_text(folder.path() / "catalog.json", R"({"format": "feasiflow-catalog", "format_version": 1, "name": "mine", "grid_mm": 50, "units": "m",
    "types": [{"name": "panel", "mesh": "panel.obj", "role": "member"}, {"name": "block", "mesh": "block.obj", "role": "connector"}]})");
  const auto metres = run_cli({"parts", "check", (folder.path() / "catalog.json").string(), "--parts", "3", "--designs", "2"});
  EXPECT_NE(metres.out.find("panel                member     400 × 18 × 200 mm"), std::string::npos) << metres.out << metres.err;
  expect_one_line_error(run_cli({"parts"}), "--out: is required");
}

}  // namespace
}  // namespace feasiflow
