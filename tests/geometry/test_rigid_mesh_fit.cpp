#include <gtest/gtest.h>

#include <cmath>

#include "common/part_types.h"
#include "geometry/import_scene.h"
#include "geometry/load_mesh.h"
#include "geometry/match_catalog_types.h"
#include "geometry/rigid_mesh_fit.h"
#include "geometry/write_obj.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using geometry::RigidShape;

Eigen::Isometry3d motion(double angle_deg, const Eigen::Vector3d& axis, const Eigen::Vector3d& shift_mm) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(angle_deg * M_PI / 180.0, axis.normalized()).toRotationMatrix();
  t.translation() = shift_mm;
  return t;
}

// Three bars from one corner along x, y and z, 30, 20 and 10 mm long: a shape with no mirror symmetry.
geometry::TriangleMesh tripod() {
  const geometry::TriangleMesh x = test::box_mesh({0, 0, 0}, {30, 4, 4}), y = test::box_mesh({0, 0, 0}, {4, 20, 4}),
                               z = test::box_mesh({0, 0, 0}, {4, 4, 10});
  geometry::TriangleMesh out;
  out.vertices_mm.resize(24, 3);
  out.faces.resize(36, 3);
  int k = 0;
  for (const auto* box : {&x, &y, &z}) {
    out.vertices_mm.middleRows(8 * k, 8) = box->vertices_mm;
    out.faces.middleRows(12 * k, 12) = box->faces.array() + 8 * k;
    ++k;
  }
  return out;
}

// The largest distance from a vertex of a, placed by pose, to the nearest vertex of b (mm).
double vertex_offset(const geometry::TriangleMesh& a, const Eigen::Isometry3d& pose, const geometry::TriangleMesh& b) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < a.vertices_mm.rows(); ++i) {
    const Eigen::Vector3d p = pose * Eigen::Vector3d(a.vertices_mm.row(i).transpose());
    worst = std::max(worst, (b.vertices_mm.rowwise() - p.transpose()).rowwise().norm().minCoeff());
  }
  return worst;
}

TEST(RigidMeshFit, FindsTheMotionOfAShapeWithoutSymmetry) {
  const geometry::TriangleMesh reference = tripod();
  const Eigen::Isometry3d moved_by = motion(123.0, {1, -2, 0.5}, {250, -40, 17});
  const geometry::TriangleMesh mesh = geometry::transformed(reference, moved_by);
  const geometry::RigidFit fit = geometry::fit_rigidly(RigidShape(mesh), RigidShape(reference));
  EXPECT_LT(fit.deviation_mm, 1e-6);
  EXPECT_TRUE(fit.reference_to_mesh.isApprox(moved_by, 1e-6));
}

TEST(RigidMeshFit, TurnedCubesAndSquareBarsAreFoundAtAnyAngle) {
  // Equal moments about two or three axes leave the principal axes undefined: the fit must try
  // turns. The slotted 40×40 profile is such a bar.
  for (const auto& reference : {test::box_mesh({0, 0, 0}, {30, 30, 30}), test::box_mesh({-20, -20, 0}, {20, 20, 300}),
                                geometry::load_mesh(test::source_path("samples/data/parts/profile_200.obj"))}) {
    for (const double angle : {7.0, 22.5, 37.0, 61.0}) {
      const geometry::TriangleMesh mesh = geometry::transformed(reference, motion(angle, {0.3, 0.2, 1.0}, {5, 6, 7}));
      const geometry::RigidFit fit = geometry::fit_rigidly(RigidShape(mesh), RigidShape(reference));
      EXPECT_LT(fit.deviation_mm, 1e-4) << angle;
      // A symmetric shape has several fits; each puts the reference's corners on the mesh's.
      EXPECT_LT(vertex_offset(reference, fit.reference_to_mesh, mesh), 1e-4) << angle;
    }
  }
}

TEST(RigidMeshFit, AMillimetreLongerBoxIsHalfAMillimetreOffAtEachEnd) {
  const geometry::TriangleMesh reference = test::box_mesh({0, 0, 0}, {40, 60, 200});
  const geometry::TriangleMesh longer = geometry::transformed(test::box_mesh({0, 0, 0}, {40, 60, 201}), motion(90, {1, 0, 0}, {0, 0, 0}));
  EXPECT_NEAR(geometry::fit_rigidly(RigidShape(longer), RigidShape(reference)).deviation_mm, 0.5, 0.05);
}

TEST(RigidMeshFit, OtherTessellationsOfOneCylinderMatchWithinTheirSagitta) {
  // A 10 mm radius cylinder as a 32-gon and as a 48-gon, turned: they differ by at most the
  // 32-gon's sagitta, r (1 − cos(π/32)) = 0.048 mm.
  const geometry::TriangleMesh coarse = test::cylinder_mesh(10.0, 50.0, 32);
  const geometry::TriangleMesh fine = geometry::transformed(test::cylinder_mesh(10.0, 50.0, 48, 0.0, 3.0), motion(75, {1, 1, 0}, {100, 0, 0}));
  const double deviation = geometry::fit_rigidly(RigidShape(fine), RigidShape(coarse)).deviation_mm;
  EXPECT_LT(deviation, 0.06);
  EXPECT_GT(deviation, 0.01);
}

TEST(RigidMeshFit, ShapesOfOtherSizesDoNotFit) {
  const RigidShape panel(test::box_mesh({0, 0, 0}, {18, 300, 400})), taller(test::box_mesh({0, 0, 0}, {18, 300, 600}));
  EXPECT_TRUE(std::isinf(geometry::fit_rigidly(panel, taller).deviation_mm));
  // A tube is not the rod of its outer wall.
  const RigidShape tube(test::cylinder_mesh(10.0, 50.0, 32, 8.0)), rod(test::cylinder_mesh(10.0, 50.0, 32));
  EXPECT_GT(geometry::fit_rigidly(tube, rod).deviation_mm, 1.0);
}

// A folder of world-placed meshes, as a CAD tool exports each part: catalog meshes moved by known
// motions, a box the catalog lacks and a mirror image.
struct PlacedParts {
  common::PartCatalog catalog = common::read_part_catalog(test::source_path("samples/data/catalogs/flat-pack/catalog.json"));
  std::vector<std::pair<std::string, Eigen::Isometry3d>> placed{
      {"side_panel_600", motion(90, {1, 0, 0}, {0, 0, 300})},
      {"side_panel_400", motion(90, {0, 1, 0}, {500, 0, 0})},
      {"shelf_board_400", motion(30, {0, 0, 1}, {0, 200, 18})},
      {"corner_block", motion(45, {1, 1, 1}, {-100, -100, 0})},
  };
};

TEST(MatchCatalogTypes, ImportedPartsGetTheirTypeAndAPoseThatPutsTheTypesMeshWhereThePartWas) {
  const test::TemporaryFolder dir;
  const PlacedParts parts;
  std::map<std::string, geometry::TriangleMesh> world;
  for (const auto& [type, pose] : parts.placed) {
    world[type] = geometry::transformed(geometry::load_mesh(parts.catalog.mesh_file(*parts.catalog.find(type))), pose);
    geometry::write_obj(world[type], dir.path() / (type + "_part.obj"), type);
  }
  geometry::write_obj(test::box_mesh({0, 0, 0}, {25, 25, 80}), dir.path() / "unknown_part.obj", "no catalog type");
  geometry::write_obj(geometry::transformed(tripod(), motion(10, {0, 0, 1}, {0, 0, 0})), dir.path() / "tripod_part.obj", "a chiral part");

  common::PartCatalog with_tripod = parts.catalog;
  const test::TemporaryFolder catalog_dir;
  geometry::TriangleMesh mirrored_tripod = tripod();
  mirrored_tripod.vertices_mm.col(0) *= -1.0;
  mirrored_tripod.faces.col(1).swap(mirrored_tripod.faces.col(2));
  geometry::write_obj(mirrored_tripod, catalog_dir.path() / "tripod_left.obj", "the tripod's mirror image");
  for (common::PartType& t : with_tripod.types) {
    std::filesystem::copy_file(parts.catalog.mesh_file(t), catalog_dir.path() / t.mesh);
  }
  with_tripod.folder = catalog_dir.path();
  with_tripod.types.push_back({"tripod_left", common::PartRole::member, "tripod_left.obj", 4, "", 0});

  geometry::ImportedScene scene = geometry::import_scene(dir.path(), "placed");
  const std::vector<geometry::CatalogTypeMatch> matches = geometry::match_catalog_types(scene, with_tripod, 0.5);
  ASSERT_EQ(matches.size(), 6u);
  for (std::size_t i = 0; i < matches.size(); ++i) {
    const geometry::AssemblyPart& part = scene.assembly.parts[i];
    const std::string expected = part.id.substr(0, part.id.size() - std::string("_part").size());
    if (expected == "unknown" || expected == "tripod") {
      EXPECT_EQ(matches[i].type, "") << part.id;
      EXPECT_EQ(part.type, "") << part.id;
      EXPECT_EQ(matches[i].mirror_image, expected == "tripod") << part.id;
      if (expected == "tripod") {
        EXPECT_EQ(matches[i].nearest_type, "tripod_left");
      }
      continue;
    }
    EXPECT_EQ(matches[i].type, expected);
    EXPECT_EQ(part.type, expected);
    EXPECT_EQ(part.mesh_ref, "meshes/catalog/" + expected + ".obj");
    EXPECT_LT(matches[i].deviation_mm, 1e-3);
    const geometry::TriangleMesh& type_mesh = scene.meshes[static_cast<std::size_t>(scene.mesh_of_part[i])];
    EXPECT_LT(vertex_offset(type_mesh, part.pose, world.at(expected)), 1e-3) << part.id;
  }

  const test::TemporaryFolder out;
  geometry::write_imported_scene(scene, out.path() / "design");
  const geometry::Assembly read = geometry::read_assembly(out.path() / "design");
  EXPECT_EQ(read.parts[0].type, scene.assembly.parts[0].type);
  EXPECT_TRUE(std::filesystem::exists(out.path() / "design/meshes/catalog/corner_block.obj"));
}

}  // namespace
}  // namespace feasiflow
