#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>

#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

// The numbers of an embedding CSV (id, n_parts, feasible, split, e0…), row by row.
std::vector<std::vector<double>> embedding_values(const std::string& csv) {
  std::vector<std::vector<double>> rows;
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);  // header
  while (std::getline(lines, line)) {
    std::vector<double> row;
    std::istringstream fields(line);
    std::string field;
    for (int column = 0; std::getline(fields, field, ','); ++column) {
      if (column >= 4) row.push_back(std::stod(field));
    }
    rows.push_back(row);
  }
  return rows;
}

// Two ranks train data-parallel (each half of every batch, gradients summed over c10d/Gloo): the
// model is the one process's up to the order of floating-point sums — the same validation accuracy
// every epoch, losses within 1e-5 relative — and only rank 0 writes it. Embeddings agree within a
// few learning rates (2e-3): Adam's first steps move every weight by ±lr whatever its gradient's
// size, so a gradient of 0 in one process and 1e-12 in the other moves a weight by lr (with lr
// 1e-5 the embeddings agree within 1.1e-5).
TEST(CliGrace, OnTwoRanksTrainsTheModelOfOneProcess) {
#ifndef FEASIFLOW_WITH_MPI
  GTEST_SKIP() << "built without MPI (FEASIFLOW_MPI=OFF)";
#endif
  test::TemporaryFolder folder;
  const auto data = (folder.path() / "data").string();
  ASSERT_EQ(test::run_cli({"generate", "--parts", "4,5", "--count", "24", "--seed", "5", "--out", data, "--quiet"}).exit_code, 0);
  auto train = [&](const std::string& name) {
    return std::vector<std::string>{"train-grace", "--data", data, "--out", (folder.path() / name).string(), "--epochs", "3",
                                    "--hidden", "16", "--batch-size", "32", "--threads", "1"};
  };
  const auto one = test::run_cli(train("one")), two = test::run_cli_on_ranks(2, train("two"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const auto history_one = nlohmann::json::parse(test::read_text(folder.path() / "one/model.json"))["training"]["history"];
  const auto history_two = nlohmann::json::parse(test::read_text(folder.path() / "two/model.json"))["training"]["history"];
  ASSERT_EQ(history_one.size(), 3u);
  ASSERT_EQ(history_two.size(), 3u);
  for (std::size_t e = 0; e < 3; ++e) {
    EXPECT_EQ(history_two[e]["val_step_accuracy"], history_one[e]["val_step_accuracy"]) << "epoch " << e + 1;
    const double a = history_one[e]["train_loss"], b = history_two[e]["train_loss"];
    EXPECT_NEAR(b, a, 1e-5 * std::abs(a)) << "epoch " << e + 1;
  }
  for (const std::string name : {"one", "two"}) {
    const auto embedded = test::run_cli({"embed", "--data", data, "--model", (folder.path() / name).string(), "--out",
                                         (folder.path() / (name + ".csv")).string()});
    ASSERT_EQ(embedded.exit_code, 0) << embedded.err;
  }
  const auto e1 = embedding_values(test::read_text(folder.path() / "one.csv")), e2 = embedding_values(test::read_text(folder.path() / "two.csv"));
  ASSERT_EQ(e1.size(), e2.size());
  ASSERT_FALSE(e1.empty());
  double largest = 0.0;
  for (std::size_t r = 0; r < e1.size(); ++r) {
    ASSERT_EQ(e1[r].size(), e2[r].size());
    for (std::size_t c = 0; c < e1[r].size(); ++c) largest = std::max(largest, std::abs(e1[r][c] - e2[r][c]));
  }
  EXPECT_LE(largest, 5 * 2e-3);
}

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
  const auto doc = nlohmann::json::parse(sequenced.out);
  EXPECT_EQ(doc["schema"], "feasiflow.sequence");
  const auto& s = doc["designs"];
  EXPECT_EQ(s[0]["design"], "l_joint");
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
