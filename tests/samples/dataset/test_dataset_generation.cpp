#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>

#include "common/input_error.h"
#include "geometry/assembly_geometry.h"
#include "geometry/swept_collision.h"
#include "samples/catalog/part_catalog.h"
#include "samples/dataset/dataset_generation.h"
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

samples::DatasetOptions small_options(int threads) {
  samples::DatasetOptions o;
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
  EXPECT_EQ(one.size(), 70u + 3u + 2u);  // assemblies, catalog meshes, manifest and dataset.json
  EXPECT_TRUE(one == two);
}

TEST(Dataset, SplitsAreThePapers) {
  test::TemporaryFolder folder;
  samples::generate_dataset(small_options(2), folder.path());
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
  std::filesystem::remove_all(resumed / "a5-000003");
  std::filesystem::remove_all(resumed / "a6-000010");
  test::write_text(resumed / ".partial-a5-000003/assembly.json", "{\"half\": ");
  const auto summary = samples::generate_dataset(small_options(1), resumed);
  EXPECT_EQ(summary.per_part_count[0].reused + summary.per_part_count[1].reused, 68);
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
