#include <gtest/gtest.h>

#include "common/input_error.h"
#include "geometry/assembly.h"
#include "geometry/assembly_geometry.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using common::InputError;

// Writes an assembly.json with the given parts JSON (and optional extra top-level fields).
std::filesystem::path write_assembly(const test::TemporaryFolder& folder, const std::string& parts,
                                     const std::string& extra = "") {
  test::export_mesh(test::box_mesh({0, 0, 0}, {40, 40, 40}), folder.path() / "meshes/cube.obj", "obj");
  const auto file = folder.path() / "a/assembly.json";
  test::write_text(file, "{\"name\": \"t\", \"units\": \"mm\", \"parts\": " + parts + extra + "}");
  return file;
}

std::string cube_part(const std::string& id, const std::string& pose) {
  return "{\"id\": \"" + id + "\", \"mesh\": \"../meshes/cube.obj\", \"pose\": " + pose + "}";
}

// The field named in the error of reading file.
std::string error_field(const std::filesystem::path& file) {
  try {
    geometry::read_assembly(file);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.string());
    return e.field();
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST(Assembly, ReadsPartsPosesAndLabel) {
  test::TemporaryFolder folder;
  const auto file = write_assembly(
      folder, "[" + cube_part("a", test::pose_json(0, 0, 0, 0)) + "," + cube_part("b", test::pose_json(90, 40, 0, 0)) + "]",
      ", \"label\": {\"feasible\": true, \"sequences\": [[\"a\", \"b\"]]}");
  const geometry::Assembly assembly = geometry::read_assembly(file.parent_path());
  ASSERT_EQ(assembly.parts.size(), 2u);
  EXPECT_EQ(assembly.parts[1].id, "b");
  EXPECT_EQ(assembly.parts[1].mesh_file, folder.path() / "meshes/cube.obj");
  EXPECT_NEAR(assembly.parts[1].pose.translation().x(), 40.0, 1e-12);
  ASSERT_TRUE(assembly.label.has_value());
  EXPECT_TRUE(assembly.label->feasible);
  EXPECT_EQ(assembly.label->sequences, (std::vector<std::vector<std::string>>{{"a", "b"}}));
}

TEST(Assembly, JsonRoundTrip) {
  test::TemporaryFolder folder;
  const auto file = write_assembly(folder, "[" + cube_part("a", test::pose_json(30, 1, 2, 3)) + "]",
                                   ", \"label\": {\"feasible\": false, \"reasons\": {\"a\": \"blocked\"}}");
  const geometry::Assembly first = geometry::read_assembly(file);
  const geometry::Assembly second = geometry::parse_assembly(geometry::assembly_to_json(first), file);
  EXPECT_TRUE(first.parts[0].pose.isApprox(second.parts[0].pose, 1e-15));
  EXPECT_EQ(geometry::assembly_to_json(first), geometry::assembly_to_json(second));
  EXPECT_EQ(second.label->reasons["a"], "blocked");
}

TEST(Assembly, UnitsScalePosesAndMeshes) {
  test::TemporaryFolder folder;
  test::export_mesh(test::box_mesh({0, 0, 0}, {0.04, 0.04, 0.04}), folder.path() / "cube_m.obj", "obj");
  test::write_text(folder.path() / "assembly.json",
                   "{\"name\": \"m\", \"units\": \"m\", \"parts\": [{\"id\": \"a\", \"mesh\": \"cube_m.obj\", "
                   "\"pose\": " + test::pose_json(0, 0.1, 0, 0) + "}]}");
  const geometry::Assembly assembly = geometry::read_assembly(folder.path());
  EXPECT_NEAR(assembly.parts[0].pose.translation().x(), 100.0, 1e-9);
  const auto geometry = geometry::derive_assembly_geometry(assembly);
  EXPECT_NEAR(geometry.parts[0].volume_mm3, 64000.0, 1e-2);  // the OBJ holds floats
  EXPECT_NEAR(geometry.surfaces[0].area_mm2, 1600.0, 1e-3);
}

TEST(Assembly, RejectsDuplicatePartIds) {
  test::TemporaryFolder folder;
  const auto p = test::pose_json(0, 0, 0, 0);
  EXPECT_EQ(error_field(write_assembly(folder, "[" + cube_part("a", p) + "," + cube_part("a", p) + "]")),
            "parts[1].id");
}

// Names and ids that would break a file name, a report section or a C string are refused.
TEST(Assembly, RejectsEmptyIdsAndNamesWithSeparatorsOrControlCharacters) {
  test::TemporaryFolder folder;
  const auto p = test::pose_json(0, 0, 0, 0);
  EXPECT_EQ(error_field(write_assembly(folder, "[" + cube_part("", p) + "]")), "parts[0].id");
  EXPECT_EQ(error_field(write_assembly(folder, "[" + cube_part("a/b", p) + "]")), "parts[0].id");
  EXPECT_EQ(error_field(write_assembly(folder, "[" + cube_part("a\\u0000b", p) + "]")), "parts[0].id");
  const auto file = folder.path() / "a/assembly.json";
  for (const char* name : {"", "../x", "a\\\\b", "tab\\there"}) {
    test::write_text(file, std::string("{\"name\": \"") + name + "\", \"parts\": [" + cube_part("a", p) + "]}");
    EXPECT_EQ(error_field(file), "name") << name;
  }
  test::write_text(file, "{\"name\": \"ok-1.5_x\", \"parts\": [" + cube_part("a", p) + "]}");
  EXPECT_EQ(geometry::read_assembly(file).name, "ok-1.5_x");
}

TEST(Assembly, RejectsNonRigidPose) {
  test::TemporaryFolder folder;
  EXPECT_EQ(error_field(write_assembly(folder, "[" + cube_part("a", "[[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]") + "]")),
            "parts[0].pose");
}

TEST(Assembly, RejectsReflection) {
  test::TemporaryFolder folder;
  EXPECT_EQ(error_field(write_assembly(folder, "[" + cube_part("a", "[[-1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]") + "]")),
            "parts[0].pose");
}

TEST(Assembly, RejectsNonNumericAndOverflowingPose) {
  test::TemporaryFolder folder;
  EXPECT_EQ(error_field(write_assembly(folder, "[" + cube_part("a", "[[1,0,0,null],[0,1,0,0],[0,0,1,0],[0,0,0,1]]") + "]")),
            "parts[0].pose");
  // 1e300 mm is a number but no place: farther than 1 km, refused by name (also in metres).
  EXPECT_EQ(error_field(write_assembly(folder, "[" + cube_part("a", "[[1,0,0,1e300],[0,1,0,0],[0,0,1,0],[0,0,0,1]]") + "]")),
            "parts[0].pose");
  // Out of double range: JSON itself is rejected (no field to name).
  EXPECT_EQ(error_field(write_assembly(folder, "[" + cube_part("a", "[[1,0,0,1e999],[0,1,0,0],[0,0,1,0],[0,0,0,1]]") + "]")),
            "");
}

TEST(Assembly, RejectsWrongSchema) {
  test::TemporaryFolder folder;
  EXPECT_EQ(error_field(write_assembly(folder, "{}")), "parts");
  EXPECT_EQ(error_field(write_assembly(folder, "[]")), "parts");
  EXPECT_EQ(error_field(write_assembly(folder, "[{\"id\": \"a\", \"pose\": " + test::pose_json(0, 0, 0, 0) + "}]")),
            "parts[0].mesh");
  EXPECT_EQ(error_field(write_assembly(folder, "[{\"id\": 7, \"mesh\": \"x.obj\"}]")), "parts[0].id");
  EXPECT_EQ(error_field(write_assembly(folder, "[" + cube_part("a", test::pose_json(0, 0, 0, 0)) + "]", ", \"colour\": 1")),
            "colour");
  EXPECT_EQ(error_field(write_assembly(folder, "[" + cube_part("a", test::pose_json(0, 0, 0, 0)) + "]",
                                       ", \"label\": {\"feasible\": true, \"sequences\": [[\"a\", \"zz\"]]}")),
            "label.sequences[0]");
}

TEST(Assembly, RejectsInvalidJson) {
  test::TemporaryFolder folder;
  test::write_text(folder.path() / "assembly.json", "{\"name\": ");
  EXPECT_EQ(error_field(folder.path() / "assembly.json"), "");
}

TEST(AssemblyGeometry, MissingMeshNamesThePartAndTheFile) {
  test::TemporaryFolder folder;
  const auto file = write_assembly(folder, "[{\"id\": \"p7\", \"mesh\": \"../meshes/none.stl\", \"pose\": " +
                                               test::pose_json(0, 0, 0, 0) + "}]");
  try {
    geometry::derive_assembly_geometry(geometry::read_assembly(file));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (folder.path() / "meshes/none.stl").string());
    EXPECT_EQ(e.field(), "mesh of part 'p7'");
  }
}

}  // namespace
}  // namespace feasiflow
