#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>

#include "common/input_error.h"
#include "geometry/assembly_geometry.h"
#include "geometry/import_scene.h"
#include "geometry/write_obj.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

// A glTF 2.0 scene (metres) of one 40 mm cube mesh, instanced by three nodes: "base" with its
// lowest point 100 mm up, "top" resting on it, "long" scaled ×2 along x beside them.
void write_gltf_scene(const std::filesystem::path& folder) {
  const float h = 0.02f;
  const float corners[8][3] = {{-h, -h, -h}, {h, -h, -h}, {h, h, -h}, {-h, h, -h}, {-h, -h, h}, {h, -h, h}, {h, h, h}, {-h, h, h}};
  const std::uint16_t faces[36] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
  std::ofstream bin(folder / "cube.bin", std::ios::binary);
  bin.write(reinterpret_cast<const char*>(corners), sizeof corners);
  bin.write(reinterpret_cast<const char*>(faces), sizeof faces);
  bin.close();
  test::write_text(folder / "scene.gltf", R"({
  "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1, 2]}],
  "nodes": [{"name": "base", "mesh": 0, "translation": [0, 0, 0.12]},
            {"name": "top", "mesh": 0, "translation": [0, 0, 0.16]},
            {"name": "long", "mesh": 0, "translation": [0.2, 0, 0.12], "scale": [2, 1, 1]}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
  "buffers": [{"uri": "cube.bin", "byteLength": 168}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 96}, {"buffer": 0, "byteOffset": 96, "byteLength": 72}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC3", "min": [-0.02, -0.02, -0.02], "max": [0.02, 0.02, 0.02]},
                {"bufferView": 1, "componentType": 5123, "count": 36, "type": "SCALAR"}]
})");
}

double contact_area(const geometry::AssemblyGeometry& g, const std::string& a, const std::string& b) {
  double area = 0.0;
  for (const auto& c : g.contacts) {
    const std::string pa = g.parts[g.surface_part[c.surface_a]].id, pb = g.parts[g.surface_part[c.surface_b]].id;
    if ((pa == a && pb == b) || (pa == b && pb == a)) area += c.area_mm2;
  }
  return area;
}

TEST(ImportScene, GltfNodesBecomePartsPosedByTheirWorldTransforms) {
  test::TemporaryFolder folder;
  write_gltf_scene(folder.path());
  geometry::SceneImportOptions options;
  options.scale_to_mm = 1000.0;
  const geometry::ImportedScene scene = geometry::import_scene(folder.path() / "scene.gltf", "cubes", options);
  ASSERT_EQ(scene.assembly.parts.size(), 3u);
  EXPECT_EQ(scene.assembly.parts[0].id, "base");
  EXPECT_EQ(scene.assembly.parts[1].id, "top");
  EXPECT_EQ(scene.assembly.parts[2].id, "long");
  // The rigid nodes share the cube; the scaled one has its own mesh, its scale inside it.
  EXPECT_EQ(scene.meshes.size(), 2u);
  EXPECT_EQ(scene.mesh_of_part[0], scene.mesh_of_part[1]);
  EXPECT_TRUE(scene.assembly.parts[0].pose.translation().isApprox(Eigen::Vector3d(0, 0, 120), 1e-6));
  EXPECT_TRUE(scene.assembly.parts[2].pose.linear().isIdentity(1e-12));

  geometry::write_imported_scene(scene, folder.path() / "out");
  const geometry::AssemblyGeometry g = geometry::derive_assembly_geometry(geometry::read_assembly(folder.path() / "out"));
  EXPECT_NEAR(g.table_z_mm, 100.0, 1e-4);
  EXPECT_NEAR(g.parts[0].world_mesh.vertices_mm.col(2).minCoeff(), 0.0, 1e-4);
  EXPECT_NEAR(contact_area(g, "base", "top"), 1600.0, 1e-2);
  EXPECT_NEAR(g.parts[2].extents_mm.x(), 80.0, 1e-4);
  EXPECT_NEAR(g.parts[2].extents_mm.y(), 40.0, 1e-4);
  EXPECT_DOUBLE_EQ(contact_area(g, "base", "long"), 0.0);  // 140 mm apart
  EXPECT_TRUE(g.warnings.empty());
}

// The same scene through the other formats CAD tools export (COLLADA, ASCII FBX and GLB converted
// with assimp's exporters; its binary FBX and 3MF exporters write files that lose the scene, so
// 3MF has a hand-written file below): three parts, the two stacked cubes touching over 1600 mm², the
// scaled one 80 mm long.
class SceneFormat : public testing::TestWithParam<std::pair<std::string, std::string>> {};

// The stacked cubes touch over 1600 mm² and one part is the 80 mm one.
void expect_the_cube_scene(const geometry::ImportedScene& scene, const std::filesystem::path& out) {
  ASSERT_EQ(scene.assembly.parts.size(), 3u);
  geometry::write_imported_scene(scene, out);
  const geometry::AssemblyGeometry g = geometry::derive_assembly_geometry(geometry::read_assembly(out));
  double stacked = 0.0;
  int long_parts = 0;
  for (const auto& c : g.contacts) stacked += c.area_mm2;
  for (const auto& p : g.parts) long_parts += std::abs(p.extents_mm.x() - 80.0) < 1e-3 ? 1 : 0;
  EXPECT_NEAR(stacked, 1600.0, 1e-2);
  EXPECT_EQ(long_parts, 1);
}

TEST_P(SceneFormat, NodesBecomePartsWithTheirContacts) {
  const auto& [format_id, extension] = GetParam();
  test::TemporaryFolder folder;
  write_gltf_scene(folder.path());
  const std::filesystem::path file = folder.path() / ("scene." + extension);
  test::convert_scene(folder.path() / "scene.gltf", file, format_id);
  geometry::SceneImportOptions options;
  options.scale_to_mm = 1000.0;
  expect_the_cube_scene(geometry::import_scene(file, "cubes", options), folder.path() / "out");
}

// 3MF (millimetres by its unit attribute), written by hand: build items placed by their transforms.
TEST(ImportScene, ThreeMfBuildItemsBecomePartsPosedByTheirTransforms) {
  test::TemporaryFolder folder;
  const geometry::ImportedScene scene = geometry::import_scene(test::source_path("tests/geometry/scene_fixture/cubes.3mf"), "cubes", {});
  EXPECT_TRUE(scene.assembly.parts[1].pose.translation().isApprox(Eigen::Vector3d(0, 0, 160), 1e-9));
  expect_the_cube_scene(scene, folder.path() / "out");
}

INSTANTIATE_TEST_SUITE_P(CadExports, SceneFormat,
                         testing::Values(std::make_pair("collada", "dae"), std::make_pair("fbxa", "fbx"),
                                         std::make_pair("glb2", "glb")),
                         [](const auto& info) { return info.param.first; });

TEST(ImportScene, ObjObjectsBecomePartsAndAYUpFileIsTurned) {
  test::TemporaryFolder folder;
  // Two 30 × 60 × 20 mm blocks side by side along x, 60 mm tall along the file's y (up).
  std::string obj = "o left\n";
  const auto block = [&](double x0, int base) {
    for (int c = 0; c < 8; ++c) {
      obj += "v " + std::to_string(x0 + (c & 1 ? 30 : 0)) + " " + std::to_string(c & 2 ? 60 : 0) + " " + std::to_string(c & 4 ? 20 : 0) + "\n";
    }
    const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : q) {
      obj += "f " + std::to_string(base + f[0]) + " " + std::to_string(base + f[1]) + " " + std::to_string(base + f[2]) + " " +
             std::to_string(base + f[3]) + "\n";
    }
  };
  block(0, 1);
  obj += "o right\n";
  block(30, 9);
  test::write_text(folder.path() / "blocks.obj", obj);
  geometry::SceneImportOptions options;
  options.up = geometry::UpAxis::y;
  const geometry::ImportedScene scene = geometry::import_scene(folder.path() / "blocks.obj", "blocks", options);
  ASSERT_EQ(scene.assembly.parts.size(), 2u);
  EXPECT_EQ(scene.assembly.parts[0].id, "left");
  EXPECT_EQ(scene.assembly.parts[1].id, "right");
  geometry::write_imported_scene(scene, folder.path() / "out");
  const geometry::AssemblyGeometry g = geometry::derive_assembly_geometry(geometry::read_assembly(folder.path() / "out"));
  const Eigen::MatrixX3d& v = g.parts[0].world_mesh.vertices_mm;
  EXPECT_NEAR(v.col(2).maxCoeff() - v.col(2).minCoeff(), 60.0, 1e-6);  // the file's y is up
  EXPECT_NEAR(contact_area(g, "left", "right"), 60.0 * 20.0, 1e-3);
}

TEST(ImportScene, AFolderOfPlacedMeshesGivesIdentityPoses) {
  test::TemporaryFolder folder;
  std::filesystem::create_directories(folder.path() / "parts");
  geometry::write_obj(test::box_mesh({0, 0, 0}, {100, 40, 40}), folder.path() / "parts/beam.obj", "beam");
  test::export_mesh(test::box_mesh({30, 0, 40}, {70, 40, 60}), folder.path() / "parts/block.stl", "stlb");
  test::write_text(folder.path() / "parts/notes.txt", "not a mesh");
  const geometry::ImportedScene scene = geometry::import_scene(folder.path() / "parts", "placed");
  ASSERT_EQ(scene.assembly.parts.size(), 2u);
  EXPECT_EQ(scene.assembly.parts[0].id, "beam");
  EXPECT_EQ(scene.assembly.parts[1].id, "block");
  for (const auto& p : scene.assembly.parts) EXPECT_TRUE(p.pose.matrix().isIdentity(1e-12));
  geometry::write_imported_scene(scene, folder.path() / "out");
  const geometry::AssemblyGeometry g = geometry::derive_assembly_geometry(geometry::read_assembly(folder.path() / "out"));
  EXPECT_NEAR(contact_area(g, "beam", "block"), 40.0 * 40.0, 1e-3);
}

TEST(ImportScene, AFolderWithoutMeshesIsRefused) {
  test::TemporaryFolder folder;
  test::write_text(folder.path() / "readme.txt", "nothing here");
  EXPECT_THROW(geometry::import_scene(folder.path(), "empty"), common::InputError);
}

// An open mesh (a box without its top) is named in the geometry's warnings.
TEST(ImportScene, AnOpenMeshIsWarnedAbout) {
  test::TemporaryFolder folder;
  geometry::TriangleMesh box = test::box_mesh({0, 0, 0}, {50, 50, 50});
  geometry::TriangleMesh open;
  open.vertices_mm = box.vertices_mm;
  std::vector<Eigen::RowVector3i> kept;
  for (Eigen::Index f = 0; f < box.faces.rows(); ++f) {
    bool on_top = true;
    for (int c = 0; c < 3; ++c) on_top = on_top && box.vertices_mm(box.faces(f, c), 2) == 50.0;
    if (!on_top) kept.push_back(box.faces.row(f));
  }
  open.faces.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t f = 0; f < kept.size(); ++f) open.faces.row(static_cast<Eigen::Index>(f)) = kept[f];
  std::filesystem::create_directories(folder.path() / "parts");
  geometry::write_obj(open, folder.path() / "parts/cup.obj", "cup");
  geometry::write_imported_scene(geometry::import_scene(folder.path() / "parts", "cup"), folder.path() / "out");
  const geometry::AssemblyGeometry g = geometry::derive_assembly_geometry(geometry::read_assembly(folder.path() / "out"));
  ASSERT_EQ(g.warnings.size(), 1u);
  EXPECT_NE(g.warnings[0].find("part 'cup'"), std::string::npos) << g.warnings[0];
  EXPECT_NE(g.warnings[0].find("4 boundary edges"), std::string::npos) << g.warnings[0];
}

}  // namespace
}  // namespace feasiflow
