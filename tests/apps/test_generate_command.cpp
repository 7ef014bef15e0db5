#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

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

}  // namespace
}  // namespace feasiflow
