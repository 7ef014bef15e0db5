#include <gtest/gtest.h>

#include "common/input_error.h"
#include "geometry/load_mesh.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using common::InputError;
using geometry::load_mesh;

class LoadMeshFormat : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

// A 40 mm cube written by assimp's exporter in each format loads back as the same closed solid.
TEST_P(LoadMeshFormat, CubeRoundTrip) {
  const auto& [format_id, extension] = GetParam();
  test::TemporaryFolder folder;
  const auto file = folder.path() / ("cube." + extension);
  test::export_mesh(test::box_mesh({0, 0, 0}, {40, 40, 40}), file, format_id);
  const geometry::TriangleMesh mesh = load_mesh(file);
  EXPECT_EQ(mesh.vertices_mm.rows(), 8);
  EXPECT_EQ(mesh.faces.rows(), 12);
  EXPECT_NEAR(geometry::enclosed_volume(mesh), 64000.0, 1e-6);
  EXPECT_NEAR(geometry::surface_area(mesh), 9600.0, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Formats, LoadMeshFormat,
                         ::testing::Values(std::make_pair("obj", "obj"), std::make_pair("stl", "stl"),
                                           std::make_pair("stlb", "stl"), std::make_pair("ply", "ply"),
                                           std::make_pair("plyb", "ply"), std::make_pair("gltf2", "gltf"),
                                           std::make_pair("glb2", "glb")),
                         [](const auto& info) { return info.param.first; });

// An inward-oriented, hand-written ASCII STL is re-oriented outward and scaled to mm.
TEST(LoadMesh, HandWrittenAsciiStlIsOrientedOutwardAndScaled) {
  test::TemporaryFolder folder;
  const geometry::TriangleMesh box = test::box_mesh({0, 0, 0}, {1, 2, 3});
  std::string stl = "solid box\n";
  for (Eigen::Index f = 0; f < box.faces.rows(); ++f) {
    stl += " facet normal 0 0 0\n  outer loop\n";
    for (int k : {0, 2, 1}) {  // reversed winding: inward
      const Eigen::RowVector3d p = box.vertices_mm.row(box.faces(f, k));
      stl += "   vertex " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
    }
    stl += "  endloop\n endfacet\n";
  }
  stl += "endsolid box\n";
  test::write_text(folder.path() / "box.stl", stl);
  const geometry::TriangleMesh mesh = load_mesh(folder.path() / "box.stl", 10.0);
  EXPECT_NEAR(geometry::enclosed_volume(mesh), 6000.0, 1e-6);
}

TEST(LoadMesh, MissingFileNamesTheFile) {
  try {
    load_mesh("/nonexistent/part.obj");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/part.obj");
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos);
  }
}

TEST(LoadMesh, MeshWithoutTrianglesIsRejected) {
  test::TemporaryFolder folder;
  test::write_text(folder.path() / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_THROW(load_mesh(folder.path() / "points.obj"), InputError);
}

TEST(LoadMesh, CorruptFileIsRejected) {
  test::TemporaryFolder folder;
  test::write_text(folder.path() / "broken.ply", "ply\nformat ascii 1.0\nelement vertex 3\nthis is not ply\n");
  EXPECT_THROW(load_mesh(folder.path() / "broken.ply"), InputError);
}

TEST(LoadMesh, NanCoordinateIsRejected) {
  test::TemporaryFolder folder;
  test::write_text(folder.path() / "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
  try {
    load_mesh(folder.path() / "nan.obj");
    FAIL() << "a NaN vertex was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (folder.path() / "nan.obj").string());
  }
}

}  // namespace
}  // namespace feasiflow
