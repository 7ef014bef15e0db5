#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "common/input_error.h"
#include "geometry/assembly_geometry.h"
#include "geometry/swept_collision.h"
#include "samples/catalog/part_catalog.h"
#include "samples/dataset/dataset_generation.h"
#include "samples/dataset/design_statistics.h"
#include "samples/generator/assembly_generator.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

// All files under folder, relative path → content.
std::map<std::string, std::string> tree(const std::filesystem::path& folder) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) {
    if (entry.is_regular_file()) files[std::filesystem::relative(entry.path(), folder).string()] = test::read_text(entry.path());
  }
  return files;
}

samples::DatasetOptions small_options(int threads, bool matched_pairs = true) {
  samples::DatasetOptions o;
  o.matched_pairs = matched_pairs;
  o.part_counts = {5, 6};
  o.counts = {40, 30};
  o.seed = 11;
  o.threads = threads;
  return o;
}

TEST(Dataset, ByteIdenticalAtOneAndTwoThreads) {
  test::TemporaryFolder folder;
  samples::generate_dataset(small_options(1), folder.path() / "one");
  samples::generate_dataset(small_options(2), folder.path() / "two");
  const auto one = tree(folder.path() / "one"), two = tree(folder.path() / "two");
  EXPECT_EQ(one.size(), 70u + 4u + 2u);  // 35 pairs, catalog meshes and catalog.json, manifest and dataset.json
  EXPECT_TRUE(one == two);
}

struct Row {
  std::string id, n_parts, feasible, n_sequences, split;
};

std::vector<Row> manifest_rows(const std::filesystem::path& data) {
  std::ifstream manifest(data / "manifest.csv");
  std::string line;
  std::getline(manifest, line);
  EXPECT_EQ(line, "id,n_parts,feasible,n_sequences,split");
  std::vector<Row> rows;
  while (std::getline(manifest, line)) {
    std::stringstream fields(line);
    Row r;
    std::getline(fields, r.id, ',');
    std::getline(fields, r.n_parts, ',');
    std::getline(fields, r.feasible, ',');
    std::getline(fields, r.n_sequences, ',');
    std::getline(fields, r.split, ',');
    rows.push_back(r);
  }
  return rows;
}

// A pair is two variants of one random design (the design itself or a one-part move of it, by one
// of the allowed steps along x or y) that the planner labels differently and whose count
// statistics are equal; splits keep pairs together, and train holds feasible designs only.
TEST(Dataset, MatchedPairsAreVariantsOfOneDesignWithEqualCounts) {
  test::TemporaryFolder folder;
  const samples::DatasetOptions options = small_options(2);
  samples::generate_dataset(options, folder.path());
  std::map<std::string, Row> by_id;
  for (const Row& r : manifest_rows(folder.path())) by_id[r.id] = r;
  ASSERT_EQ(by_id.size(), 70u);
  const double largest_step = *std::max_element(options.pair_moves_mm.begin(), options.pair_moves_mm.end());
  const common::PartCatalog& catalog = common::builtin_part_catalog();
  const std::vector<bool> is_count = samples::design_statistic_is_count(catalog);
  std::map<std::string, int> pairs_in;
  for (const auto& [id, first_row] : by_id) {
    if (id.substr(id.size() - 2) != "-0") continue;
    const std::string partner = id.substr(0, id.size() - 2) + "-1";
    ASSERT_EQ(by_id.count(partner), 1u) << id;
    const Row& second_row = by_id.at(partner);
    const auto first = geometry::read_assembly(folder.path() / id), second = geometry::read_assembly(folder.path() / partner);
    ASSERT_TRUE(first.label && second.label);
    EXPECT_NE(first.label->feasible, second.label->feasible) << id;
    EXPECT_EQ(first_row.feasible == "true", first.label->feasible);
    ASSERT_EQ(first.parts.size(), second.parts.size());
    int differing = 0;
    for (std::size_t p = 0; p < first.parts.size(); ++p) {
      EXPECT_EQ(first.parts[p].type, second.parts[p].type);
      EXPECT_TRUE(first.parts[p].pose.linear().isApprox(second.parts[p].pose.linear()));
      const Eigen::Vector3d d = second.parts[p].pose.translation() - first.parts[p].pose.translation();
      if (d.norm() < 1e-9) continue;
      ++differing;
      EXPECT_NEAR(d.z(), 0.0, 1e-12);
      EXPECT_LE(d.cwiseAbs().maxCoeff(), 2 * largest_step + 1e-9);
    }
    EXPECT_GE(differing, 1) << id;
    EXPECT_LE(differing, 2) << id;  // each half is the design or one move of it
    const Eigen::MatrixXd statistics = samples::design_statistics({&first, &second}, options.robot, catalog);
    for (Eigen::Index c = 0; c < statistics.cols(); ++c) {
      if (is_count[static_cast<std::size_t>(c)]) {
        EXPECT_EQ(statistics(0, c), statistics(1, c)) << id << " " << samples::design_statistic_names(catalog)[static_cast<std::size_t>(c)];
      }
    }
    if (first_row.split == "val" || first_row.split == "test") {
      EXPECT_EQ(first_row.split, second_row.split) << id;
    } else {
      const Row& feasible_half = first.label->feasible ? first_row : second_row;
      const Row& infeasible_half = first.label->feasible ? second_row : first_row;
      EXPECT_EQ(feasible_half.split, "train");
      EXPECT_EQ(infeasible_half.split, "unused");
    }
    ++pairs_in[first_row.n_parts + "/" + first_row.split];
  }
  for (const char* n : {"5", "6"}) {
    EXPECT_GT(pairs_in[std::string(n) + "/val"], 0);
    EXPECT_GT(pairs_in[std::string(n) + "/test"], 0);
  }
}

// Unpaired (generator version 1): the paper's splits of random designs.
TEST(Dataset, UnpairedSplitsAreThePapers) {
  test::TemporaryFolder folder;
  samples::generate_dataset(small_options(2, false), folder.path());
  std::ifstream manifest(folder.path() / "manifest.csv");
  std::string line;
  std::getline(manifest, line);
  EXPECT_EQ(line, "id,n_parts,feasible,n_sequences,split");
  std::map<std::string, std::map<std::string, int>> count;  // "<n>/<split>" → feasible → count
  int rows = 0;
  while (std::getline(manifest, line)) {
    ++rows;
    std::stringstream fields(line);
    std::string id, n, feasible, n_sequences, split;
    std::getline(fields, id, ',');
    std::getline(fields, n, ',');
    std::getline(fields, feasible, ',');
    std::getline(fields, n_sequences, ',');
    std::getline(fields, split, ',');
    ++count[n + "/" + split][feasible];
    const auto a = geometry::read_assembly(folder.path() / id);
    ASSERT_TRUE(a.label.has_value());
    EXPECT_EQ(a.label->feasible, feasible == "true");
    if (a.label->feasible) {
      EXPECT_EQ(std::to_string(a.label->sequences.size()), n_sequences);
    }
  }
  EXPECT_EQ(rows, 70);
  for (const char* n : {"5", "6"}) {
    EXPECT_EQ(count[std::string(n) + "/train"]["false"], 0);
    EXPECT_GT(count[std::string(n) + "/train"]["true"], 0);
    for (const char* split : {"/val", "/test"}) {
      EXPECT_EQ(count[n + std::string(split)]["true"], count[n + std::string(split)]["false"]) << n << split;
      EXPECT_GT(count[n + std::string(split)]["true"], 0) << n << split;
    }
  }
}

// An interrupted run leaves complete folders and maybe a partial one; the rerun ends with exactly
// what an uninterrupted run writes.
TEST(Dataset, ResumesAfterAnInterruption) {
  test::TemporaryFolder folder;
  const auto full = folder.path() / "full", resumed = folder.path() / "resumed";
  samples::generate_dataset(small_options(2), full);
  samples::generate_dataset(small_options(2), resumed);
  std::filesystem::remove(resumed / "manifest.csv");
  std::filesystem::remove_all(resumed / "a5-000003-1");  // half a pair: the pair is made again
  std::filesystem::remove_all(resumed / "a6-000010-0");
  std::filesystem::remove_all(resumed / "a6-000010-1");
  test::write_text(resumed / ".partial-a5-000003-1/assembly.json", "{\"half\": ");
  const auto summary = samples::generate_dataset(small_options(1), resumed);
  EXPECT_EQ(summary.per_part_count[0].reused + summary.per_part_count[1].reused, 66);
  EXPECT_TRUE(tree(full) == tree(resumed));
}

TEST(Dataset, RefusesAFolderMadeWithOtherOptions) {
  test::TemporaryFolder folder;
  samples::generate_dataset(small_options(2), folder.path());
  samples::DatasetOptions other = small_options(2);
  other.seed = 12;
  EXPECT_THROW(samples::generate_dataset(other, folder.path()), common::InputError);
}

}  // namespace
}  // namespace feasiflow
