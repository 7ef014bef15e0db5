// Reading a data set trusts nothing derived: a manifest whose ids leave the data folder, repeat a
// design or contradict the design's own label or part count is refused, naming the file and row.
#include <gtest/gtest.h>

#include <fstream>

#include "common/input_error.h"
#include "samples/dataset/dataset_generation.h"
#include "samples/dataset/dataset_reading.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

class TamperedManifest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new test::TemporaryFolder;
    samples::DatasetOptions o;
    o.part_counts = {5};
    o.counts = {8};
    o.seed = 5;
    o.threads = 1;
    samples::generate_dataset(o, folder_->path());
    original_ = test::read_text(folder_->path() / "manifest.csv");
  }
  static void TearDownTestSuite() { delete folder_; }
  void TearDown() override { test::write_text(folder_->path() / "manifest.csv", original_); }

  // The manifest with its first data row changed by edit; returns the error message of loading it.
  static std::string error_after(const std::function<std::string(std::string)>& edit) {
    const std::size_t start = original_.find('\n') + 1, end = original_.find('\n', start);
    test::write_text(folder_->path() / "manifest.csv", original_.substr(0, start) + edit(original_.substr(start, end - start)) + original_.substr(end));
    try {
      samples::load_assemblies(folder_->path(), "", false);
    } catch (const common::InputError& e) {
      EXPECT_EQ(e.file(), (folder_->path() / "manifest.csv").string());
      return e.what();
    }
    return "accepted";
  }
  static test::TemporaryFolder* folder_;
  static std::string original_;
};
test::TemporaryFolder* TamperedManifest::folder_ = nullptr;
std::string TamperedManifest::original_;

std::string with_field(const std::string& row, int index, const std::string& value) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (std::size_t comma; (comma = row.find(',', start)) != std::string::npos; start = comma + 1) fields.push_back(row.substr(start, comma - start));
  fields.push_back(row.substr(start));
  fields[static_cast<std::size_t>(index)] = value;
  std::string out;
  for (const auto& f : fields) out += (out.empty() ? "" : ",") + f;
  return out;
}

TEST_F(TamperedManifest, TheUntouchedOneLoads) { EXPECT_EQ(samples::load_assemblies(folder_->path(), "", false).size(), 8u); }

TEST_F(TamperedManifest, IdsThatLeaveTheDataFolderAreRefused) {
  EXPECT_NE(error_after([](std::string row) { return with_field(row, 0, "../../etc"); }).find("no folder name"), std::string::npos);
  EXPECT_NE(error_after([](std::string row) { return with_field(row, 0, "/etc"); }).find("no folder name"), std::string::npos);
  EXPECT_NE(error_after([](std::string row) { return with_field(row, 0, ".."); }).find("no folder name"), std::string::npos);
}

TEST_F(TamperedManifest, ARepeatedRowIsRefused) {
  EXPECT_NE(error_after([](std::string row) { return row + "\n" + row; }).find("duplicate id"), std::string::npos);
}

TEST_F(TamperedManifest, AFlippedLabelOrPartCountIsRefused) {
  EXPECT_NE(error_after([](std::string row) { return with_field(row, 2, row.find(",true,") != std::string::npos ? "false" : "true"); })
                .find("feasible differs from the design's own label"),
            std::string::npos);
  EXPECT_NE(error_after([](std::string row) { return with_field(row, 1, "6"); }).find("n_parts differs"), std::string::npos);
}

// Designs load on all cores: the same graphs, in the same order, as one at a time; and the error
// is the first bad design's in input order, whichever thread met it first.
TEST_F(TamperedManifest, LoadsOnAllCoresAsOneAtATime) {
  const auto all = samples::load_assemblies(folder_->path(), "", false);
  for (const auto& a : all) {
    const auto one = samples::load_assembly_paths({(folder_->path() / a.row.id).string()});
    ASSERT_EQ(one.size(), 1u);
    EXPECT_EQ(one[0].graph.surface_features, a.graph.surface_features) << a.row.id;
    EXPECT_EQ(one[0].graph.edge_features, a.graph.edge_features) << a.row.id;
    EXPECT_EQ(one[0].graph.part_ids, a.graph.part_ids) << a.row.id;
  }
  std::vector<std::string> paths;
  for (const auto& a : all) paths.push_back((folder_->path() / a.row.id).string());
  paths.insert(paths.begin() + 3, (folder_->path() / "missing-1").string());
  paths.push_back((folder_->path() / "missing-2").string());
  try {
    samples::load_assembly_paths(paths);
    FAIL() << "missing designs were loaded";
  } catch (const common::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing-1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace feasiflow
