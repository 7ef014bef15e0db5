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

  const auto sequenced = test::run_cli({"sequence", test::sample_design("l_joint"), "--model", model, "--json", "--threshold", "0"});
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
#ifdef FEASIFLOW_WITH_MPI
  // On two ranks (blocks of 16 and 16 designs), both files byte for byte those of one process.
  const auto csv2 = folder.path() / "e2.csv", npy2 = folder.path() / "e2.npy";
  const auto two = test::run_cli_on_ranks(2, {"embed", "--data", data, "--model", model, "--out", csv2.string(), "--quiet"});
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(test::read_text(csv2), text);
  ASSERT_EQ(test::run_cli_on_ranks(2, {"embed", "--data", data, "--model", model, "--out", npy2.string(), "--quiet"}).exit_code, 0);
  ASSERT_EQ(test::run_cli({"embed", "--data", data, "--model", model, "--out", npy.string(), "--quiet"}).exit_code, 0);
  EXPECT_EQ(test::read_text(npy2), test::read_text(npy));
  EXPECT_EQ(test::read_text(npy2.string() + ".ids.csv"), test::read_text(npy.string() + ".ids.csv"));
#endif

  expect_one_line_error(test::run_cli({"sequence", test::sample_design("l_joint"), "--model", folder.path().string()}), "model.json");
}

}  // namespace
}  // namespace feasiflow
