#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "common/folder_lock.h"
#include "geometry/load_mesh.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using test::expect_one_line_error;
using test::run_cli;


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

// A count no machine can hold is refused at once, not after memory grows.
TEST(CliGenerate, RefusesAnAbsurdCountOrARepeatedPartCount) {
  EXPECT_EQ(test::run_cli({"generate", "--parts", "5", "--count", "2000000000", "--out", "unused"}).exit_code, 2);
  test::expect_one_line_error(test::run_cli({"generate", "--parts", "5,5", "--count", "4", "--out", "unused"}), "--parts: 5 is given twice");
  EXPECT_FALSE(std::filesystem::exists("unused"));
}

// A catalog whose meshes are in metres (every part under a millimetre) composes no design: refused
// before anything is written.
TEST(CliGenerate, ACatalogThatMakesNoDesignLeavesNoOutput) {
  test::TemporaryFolder folder;
  const auto catalog = folder.path() / "metres";
  ASSERT_EQ(run_cli({"parts", "--catalog", "flat-pack", "--out", catalog.string(), "--quiet"}).exit_code, 0);
  for (const auto& entry : std::filesystem::directory_iterator(catalog)) {
    if (entry.path().extension() != ".obj") continue;
    std::istringstream in(test::read_text(entry.path()));
    std::string line, scaled;
    while (std::getline(in, line)) {
      double x, y, z;
      if (line.rfind("v ", 0) == 0 && std::sscanf(line.c_str(), "v %lf %lf %lf", &x, &y, &z) == 3) {
        std::ostringstream v;
        v.precision(17);
        v << "v " << x / 1000 << " " << y / 1000 << " " << z / 1000;
        line = v.str();
      }
      scaled += line + "\n";
    }
    test::write_text(entry.path(), scaled);
  }
  const auto out = folder.path() / "data";
  const auto r = run_cli({"generate", "--catalog", (catalog / "catalog.json").string(), "--parts", "5", "--count", "4", "--out", out.string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // Said in the catalog ("units": "m"), the same meshes make designs; the data set holds them in mm.
  auto doc = nlohmann::json::parse(test::read_text(catalog / "catalog.json"));
  doc["units"] = "m";
  test::write_text(catalog / "catalog.json", doc.dump());
  const auto metres = run_cli({"generate", "--catalog", (catalog / "catalog.json").string(), "--parts", "5", "--count", "12", "--seed", "3", "--out",
                               out.string(), "--quiet"});
  ASSERT_EQ(metres.exit_code, 0) << metres.err;
  const auto copied = nlohmann::json::parse(test::read_text(out / "parts" / "catalog.json"));
  EXPECT_FALSE(copied.contains("units"));
  EXPECT_EQ(copied["types"][0]["mesh"], "side_panel_400.mm.obj");
  const auto panel = geometry::load_mesh(out / "parts" / "side_panel_400.mm.obj");
  EXPECT_NEAR(panel.vertices_mm.col(0).maxCoeff() - panel.vertices_mm.col(0).minCoeff(), 400.0, 1e-6);
  // The same designs as of the catalog in mm (the meshes equal to 1e-12 mm).
  const auto mm = run_cli({"generate", "--catalog", test::source_path("samples/data/catalogs/flat-pack/catalog.json").string(), "--parts", "5",
                           "--count", "12", "--seed", "3", "--out", (folder.path() / "mm").string(), "--quiet"});
  ASSERT_EQ(mm.exit_code, 0) << mm.err;
  EXPECT_EQ(test::read_text(out / "manifest.csv"), test::read_text(folder.path() / "mm" / "manifest.csv"));
}

// A second generate into a folder that one is writing into is refused at once (it would remove
// the first one's half-written designs); once the first is done, the folder is free again.
TEST(CliGenerate, ASecondRunIntoTheSameFolderIsRefused) {
  test::TemporaryFolder folder;
  const auto out = folder.path() / "data";
  {
    const common::FolderLock running(out, "feasiflow generate");
    expect_one_line_error(run_cli({"generate", "--parts", "5", "--count", "4", "--out", out.string()}),
                          "another feasiflow generate is writing into it");
  }
  EXPECT_EQ(run_cli({"generate", "--parts", "5", "--count", "4", "--out", out.string(), "--quiet"}).exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(folder.path() / ".data.lock"));
}

// A data set's contact options are part of its description when they are not the defaults.
TEST(CliGenerate, RecordsContactOptionsThatAreNotTheDefaults) {
  test::TemporaryFolder folder;
  const auto r = test::run_cli({"generate", "--parts", "5", "--count", "6", "--seed", "3", "--max-gap-mm", "1.5", "--out",
                                (folder.path() / "data").string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto meta = nlohmann::json::parse(test::read_text(folder.path() / "data/dataset.json"));
  EXPECT_EQ(meta.at("contact").at("max_gap_mm").get<double>(), 1.5);
  const auto plain = test::run_cli({"generate", "--parts", "5", "--count", "6", "--seed", "3", "--out",
                                    (folder.path() / "plain").string(), "--quiet"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_FALSE(nlohmann::json::parse(test::read_text(folder.path() / "plain/dataset.json")).contains("contact"));
}

// Two ranks make interleaved shares of the jobs, then rank 0 writes the manifest: the data set,
// its pairs without a pair included, is the one process's, byte for byte, with no marks left.
TEST(CliGenerate, OnTwoRanksTheSameDataSetAsOneProcess) {
#ifndef FEASIFLOW_WITH_MPI
  GTEST_SKIP() << "built without MPI (FEASIFLOW_MPI=OFF)";
#endif
  test::TemporaryFolder folder;
  const auto args = [&](const std::string& out) {
    return std::vector<std::string>{"generate", "--parts", "5,6", "--count", "24,16", "--seed", "9", "--out", (folder.path() / out).string(),
                                    "--quiet"};
  };
  const auto one = test::run_cli(args("one")), two = test::run_cli_on_ranks(2, args("two"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const auto a = test::files_of(folder.path() / "one"), b = test::files_of(folder.path() / "two");
  EXPECT_GT(a.size(), 40u);
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(std::filesystem::exists(folder.path() / "two" / ".unpaired"));
  // A rerun on two ranks keeps everything (each job complete) and changes nothing.
  ASSERT_EQ(test::run_cli_on_ranks(2, args("two")).exit_code, 0);
  EXPECT_TRUE(test::files_of(folder.path() / "two") == a);
}

}  // namespace
}  // namespace feasiflow
