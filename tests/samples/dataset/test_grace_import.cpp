#include <gtest/gtest.h>

#include "common/input_error.h"
#include "samples/dataset/grace_import.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using common::InputError;

const std::string kMeshRef = "../parts";

// The hand-written 3-part fixture of tests/samples/dataset/grace_fixture: the L joint of the samples.
const std::filesystem::path kFixture = test::source_path("tests/samples/dataset/grace_fixture/a-000001");

TEST(GraceImport, ReadsPartsPosesAndSolutions) {
  const geometry::Assembly a = samples::import_grace_assembly(kFixture, kMeshRef);
  EXPECT_EQ(a.name, "a-000001");
  ASSERT_EQ(a.parts.size(), 3u);
  EXPECT_EQ(a.parts[0].id, "Part1");
  EXPECT_EQ(a.parts[0].type, "profile_200");
  EXPECT_EQ(a.parts[2].type, "angle_bracket");
  EXPECT_EQ(a.parts[2].mesh_ref, "../parts/angle_bracket.obj");
  EXPECT_NEAR(a.parts[1].pose.translation().x(), 80.0, 1e-12);
  EXPECT_NEAR(a.parts[1].pose.translation().y(), 120.0, 1e-12);
  EXPECT_NEAR(a.parts[1].pose.linear()(1, 0), 1.0, 1e-12);
  ASSERT_TRUE(a.label.has_value());
  EXPECT_TRUE(a.label->feasible);
  EXPECT_EQ(a.label->sequences.size(), 2u);
  EXPECT_EQ(a.label->sequences[0], (std::vector<std::string>{"Part1", "Part2", "Part3"}));
}

// Copies the fixture into a temporary folder and replaces one file's text.
std::filesystem::path broken_fixture(const test::TemporaryFolder& folder, const std::string& file,
                                     const std::string& text) {
  const auto copy = folder.path() / "a-broken";
  std::filesystem::copy(kFixture, copy, std::filesystem::copy_options::recursive);
  test::write_text(copy / file, text);
  return copy;
}

std::string import_error(const std::filesystem::path& folder) {
  try {
    samples::import_grace_assembly(folder, kMeshRef);
  } catch (const InputError& e) {
    return std::filesystem::path(e.file()).filename().string() + "|" + e.field();
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST(GraceImport, InfeasibleAssemblyKeepsPartialSequences) {
  test::TemporaryFolder folder;
  const auto copy = broken_fixture(folder, "solutions.csv", "");
  test::write_text(copy / "inter_solutions.csv", "Part1,Part2\n");
  const geometry::Assembly a = samples::import_grace_assembly(copy, kMeshRef);
  EXPECT_FALSE(a.label->feasible);
  EXPECT_EQ(a.label->sequences, (std::vector<std::vector<std::string>>{{"Part1", "Part2"}}));
}

TEST(GraceImport, MalformedFilesNameFileAndLine) {
  const std::string row = "1;0;0;0&0;1;0;0&0;0;1;0&0;0;0;1";
  struct Case {
    std::string file, text, expected;
  };
  const std::vector<Case> cases{
      {"assembly.spec", "Part1 item_profile_200 " + row + "\n", "assembly.spec|"},
      {"assembly.spec", "begin Pieces\nPart1 item_profile_200 1;0;0&0;1;0;0&0;0;1;0&0;0;0;1\nend Pieces\n",
       "assembly.spec|line 2"},
      {"assembly.spec", "begin Pieces\nPart1 item_widget " + row + "\nend Pieces\n", "assembly.spec|line 2"},
      {"assembly.spec", "begin Pieces\nPart1 item_profile_200 2;0;0;0&0;1;0;0&0;0;1;0&0;0;0;1\nend Pieces\n",
       "assembly.spec|line 2 matrix"},
      {"distances.csv", "Part1_surface_1,Part2_surface_9,3\n", "distances.csv|line 1"},
      {"distances.csv", "Part1_surface_1,Part2_surface_2,far\n", "distances.csv|line 1"},
      {"solutions.csv", "Part1,Part9,Part3\n", "solutions.csv|line 1"},
  };
  for (const Case& c : cases) {
    test::TemporaryFolder folder;
    EXPECT_EQ(import_error(broken_fixture(folder, c.file, c.text)), c.expected) << c.text;
  }
}

TEST(GraceImport, MissingFileIsAnError) {
  test::TemporaryFolder folder;
  const auto copy = broken_fixture(folder, "solutions.csv", "");
  std::filesystem::remove(copy / "distances.csv");
  EXPECT_EQ(import_error(copy), "distances.csv|");
}

}  // namespace
}  // namespace feasiflow
