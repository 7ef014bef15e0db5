#include <gtest/gtest.h>

#include <map>
#include <set>

#include "geometry/load_mesh.h"
#include "samples/catalog/part_catalog.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

// Every undirected edge is shared by exactly two faces, used once in each direction.
bool is_closed_and_consistently_oriented(const geometry::TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f) {
    for (int k = 0; k < 3; ++k) ++directed[{mesh.faces(f, k), mesh.faces(f, (k + 1) % 3)}];
  }
  for (const auto& [edge, count] : directed) {
    if (count != 1) return false;
    const auto reverse = directed.find({edge.second, edge.first});
    if (reverse == directed.end() || reverse->second != 1) return false;
  }
  return true;
}

const double kSection = 1600.0 - 4.0 * (8.0 * 4.5 + 16.0 * 5.0) - 8.0 * 3.4 * 3.4 * std::sin(2.0 * M_PI / 16.0);

TEST(PartCatalog, ProfilesAreWatertightWithTheSlottedSection) {
  for (double length : {200.0, 300.0}) {
    const geometry::TriangleMesh mesh = samples::make_profile_mesh(length);
    EXPECT_TRUE(is_closed_and_consistently_oriented(mesh));
    EXPECT_NEAR(geometry::enclosed_volume(mesh), kSection * length, 1e-6 * length);
    const Eigen::RowVector3d lo = mesh.vertices_mm.colwise().minCoeff(), hi = mesh.vertices_mm.colwise().maxCoeff();
    EXPECT_TRUE(lo.isApprox(Eigen::RowVector3d(-length / 2, -20, 0)));
    EXPECT_TRUE(hi.isApprox(Eigen::RowVector3d(length / 2, 20, 40)));
  }
}

TEST(PartCatalog, AngleBracketIsAWatertightL) {
  const geometry::TriangleMesh mesh = samples::make_angle_bracket_mesh();
  EXPECT_TRUE(is_closed_and_consistently_oriented(mesh));
  EXPECT_NEAR(geometry::enclosed_volume(mesh), (40.0 * 4.0 + 36.0 * 4.0) * 40.0, 1e-9);
  EXPECT_TRUE(mesh.vertices_mm.colwise().minCoeff().isApprox(Eigen::RowVector3d(0, 0, 0)));
  EXPECT_TRUE(mesh.vertices_mm.colwise().maxCoeff().isApprox(Eigen::RowVector3d(40, 40, 40)));
}

// The committed samples/data/parts/*.obj are what the catalog writes, and load back unchanged.
// Each shipped catalog's committed files are what the code writes, and read back as a catalog
// whose meshes are closed solids.
TEST(PartCatalog, CommittedCatalogsAreUpToDate) {
  const std::map<std::string, std::string> folders{{"aluminium-profiles", "samples/data/parts"}, {"flat-pack", "samples/data/catalogs/flat-pack"}};
  ASSERT_EQ(samples::shipped_catalog_names().size(), folders.size());
  for (const std::string& name : samples::shipped_catalog_names()) {
    test::TemporaryFolder folder;
    const auto committed_folder = test::source_path(folders.at(name));
    for (const auto& file : samples::write_shipped_catalog(name, folder.path())) {
      const auto committed = committed_folder / file.filename();
      EXPECT_EQ(test::read_text(file), test::read_text(committed))
          << committed << " is stale: run feasiflow parts --catalog " << name << " --update --out " << folders.at(name);
    }
    const common::PartCatalog catalog = common::read_part_catalog(committed_folder / "catalog.json");
    EXPECT_EQ(catalog.name, name);
    for (const common::PartType& t : catalog.types) {
      EXPECT_GT(geometry::enclosed_volume(geometry::load_mesh(catalog.mesh_file(t))), 0.0) << t.name;
    }
  }
  EXPECT_EQ(common::read_part_catalog(test::source_path("samples/data/parts/catalog.json")).type_names(),
            common::builtin_part_catalog().type_names());
}

}  // namespace
}  // namespace feasiflow
