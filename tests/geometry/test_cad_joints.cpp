// Joints of CAD designs, built here with known contacts: a key in a groove (its floor and both walls),
// the same with 1 mm clearance (wall contacts only within a larger gap), a tenon held by the cheeks
// of an open mortise without touching its floor — connected through interior walls only —, a tube
// lying on a plate and a dowel in the bore of a ring (curved contacts), with and without clearance.
#include <gtest/gtest.h>

#include <array>
#include <numeric>

#include "geometry/assembly_checks.h"
#include "geometry/assembly_geometry.h"
#include "geometry/write_obj.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

// A closed prism: outline (x, z) polygon with its cap triangulation, extruded along y ∈ [y0, y1].
geometry::TriangleMesh extruded(const std::vector<Eigen::Vector2d>& outline, const std::vector<std::array<int, 3>>& cap, double y0, double y1) {
  const int n = static_cast<int>(outline.size());
  geometry::TriangleMesh mesh;
  mesh.vertices_mm.resize(2 * n, 3);
  for (int i = 0; i < n; ++i) {
    mesh.vertices_mm.row(i) << outline[i].x(), y0, outline[i].y();
    mesh.vertices_mm.row(n + i) << outline[i].x(), y1, outline[i].y();
  }
  std::vector<Eigen::Vector3i> faces;
  for (const auto& t : cap) {
    faces.emplace_back(t[0], t[1], t[2]);
    faces.emplace_back(n + t[0], n + t[2], n + t[1]);
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    faces.emplace_back(i, n + j, j);
    faces.emplace_back(i, n + i, n + j);
  }
  mesh.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) mesh.faces.row(static_cast<Eigen::Index>(f)) = faces[f].transpose();
  return mesh;
}

// A 60 × 100 × 40 mm block with a 20 mm wide, 20 mm deep groove along y in its top (x ∈ [20, 40]).
geometry::TriangleMesh grooved_block() {
  return extruded({{0, 0}, {20, 0}, {40, 0}, {60, 0}, {60, 40}, {40, 40}, {40, 20}, {20, 20}, {20, 40}, {0, 40}},
                  {{0, 1, 7}, {0, 7, 8}, {0, 8, 9}, {1, 2, 6}, {1, 6, 7}, {2, 3, 4}, {2, 4, 6}, {6, 4, 5}}, 0, 100);
}

struct Joint {
  geometry::AssemblyGeometry geometry;
  std::vector<double> contact_areas;  // of the contacts between the two parts, sorted
};

// Two parts, each mesh already placed (identity poses), and the contacts between them.
Joint two_parts(const test::TemporaryFolder& folder, const geometry::TriangleMesh& a, const geometry::TriangleMesh& b,
                double max_gap_mm) {
  geometry::write_obj(a, folder.path() / "a.obj", "a");
  geometry::write_obj(b, folder.path() / "b.obj", "b");
  test::write_text(folder.path() / "assembly.json",
                   "{\"name\": \"joint\", \"parts\": [{\"id\": \"a\", \"mesh\": \"a.obj\", \"pose\": " + test::pose_json(0, 0, 0, 0) +
                       "}, {\"id\": \"b\", \"mesh\": \"b.obj\", \"pose\": " + test::pose_json(0, 0, 0, 0) + "}]}");
  geometry::GeometryOptions options;
  options.contact.max_gap_mm = max_gap_mm;
  Joint j{geometry::derive_assembly_geometry(geometry::read_assembly(folder.path()), options), {}};
  for (const auto& c : j.geometry.contacts) j.contact_areas.push_back(c.area_mm2);
  std::sort(j.contact_areas.begin(), j.contact_areas.end());
  return j;
}

Joint joint(const test::TemporaryFolder& folder, const Eigen::Vector3d& key_lo, const Eigen::Vector3d& key_hi, double max_gap_mm = 0.5) {
  return two_parts(folder, grooved_block(), test::box_mesh(key_lo, key_hi), max_gap_mm);
}

double total(const std::vector<double>& areas) { return std::accumulate(areas.begin(), areas.end(), 0.0); }

void expect_areas(const std::vector<double>& areas, const std::vector<double>& expected) {
  ASSERT_EQ(areas.size(), expected.size());
  for (std::size_t i = 0; i < areas.size(); ++i) EXPECT_NEAR(areas[i], expected[i], 1e-3) << i;
}

// The key fills the groove's width: it rests on the floor and touches both walls (20 × 60 mm each).
TEST(CadJoints, AKeyInAGrooveTouchesItsFloorAndBothWalls) {
  test::TemporaryFolder folder;
  const Joint j = joint(folder, {20, 20, 20}, {40, 80, 60});
  expect_areas(j.contact_areas, {1200, 1200, 1200});
  // The walls are surfaces of the block only because the key touches them: 6 outer faces, the
  // groove's floor and its two walls.
  EXPECT_EQ(j.geometry.parts[0].surfaces.size(), 9u);
}

// Probes that move one part measure again only that part's distances: the result is the geometry
// derived afresh, for small moves and for one that takes the key out of the groove (its walls are
// then no surfaces of the block, every index changes and all distances are measured again).
TEST(CadJoints, TheGeometryOfAMovedPartIsTheGeometryDerivedAfresh) {
  test::TemporaryFolder folder;
  const Joint j = joint(folder, {20, 20, 20}, {40, 80, 60});
  const geometry::Assembly assembly = geometry::read_assembly(folder.path());
  geometry::SegmentedMeshCache cache;
  const geometry::AssemblyGeometry before = geometry::derive_assembly_geometry(assembly, cache);
  for (const Eigen::Vector2d& step : {Eigen::Vector2d(0.0, 0.5), Eigen::Vector2d(0.0, -0.5), Eigen::Vector2d(0.0, 30.0), Eigen::Vector2d(70.0, 0.0)}) {
    for (int part = 0; part < 2; ++part) {
      const geometry::Assembly moved = geometry::moved(assembly, part, step);
      const geometry::AssemblyGeometry fresh = geometry::derive_assembly_geometry(moved, cache);
      const geometry::AssemblyGeometry probe = geometry::derive_moved_geometry(moved, part, before, cache);
      ASSERT_EQ(probe.surfaces.size(), fresh.surfaces.size());
      ASSERT_EQ(probe.contacts.size(), fresh.contacts.size());
      ASSERT_EQ(probe.distances.size(), fresh.distances.size()) << "part " << part << " by " << step.transpose();
      for (std::size_t d = 0; d < fresh.distances.size(); ++d) {
        EXPECT_EQ(probe.distances[d].surface_a, fresh.distances[d].surface_a);
        EXPECT_EQ(probe.distances[d].surface_b, fresh.distances[d].surface_b);
        EXPECT_EQ(probe.distances[d].min_mm, fresh.distances[d].min_mm);
        EXPECT_EQ(probe.distances[d].mean_mm, fresh.distances[d].mean_mm);
      }
    }
  }
  // Out of the groove the walls are gone: the fallback was taken.
  EXPECT_LT(geometry::derive_assembly_geometry(geometry::moved(assembly, 1, {70.0, 0.0}), cache).surfaces.size(), before.surfaces.size());
}

// With 1 mm of clearance on each side the walls are no contact at the default 0.5 mm gap, and are
// at 1.5 mm (a clearance fit counted as a contact).
TEST(CadJoints, AClearanceFitIsAContactWithinALargerGap) {
  test::TemporaryFolder a, b;
  expect_areas(joint(a, {21, 20, 20}, {39, 80, 60}).contact_areas, {18 * 60});
  expect_areas(joint(b, {21, 20, 20}, {39, 80, 60}, 1.5).contact_areas, {18 * 60, 20 * 60, 20 * 60});
}

// A tenon held between the cheeks, 5 mm above the floor: the cheeks are its only contacts, and
// they hold the joint together.
TEST(CadJoints, ATenonBetweenTheCheeksIsConnectedThroughThem) {
  test::TemporaryFolder folder;
  const Joint j = joint(folder, {20, 20, 25}, {40, 80, 60});
  expect_areas(j.contact_areas, {15 * 60, 15 * 60});
  EXPECT_EQ(geometry::contact_components(j.geometry), 1);
}

// Without a part inside it the groove's walls are no surfaces (as a profile's slot walls are not).
TEST(CadJoints, AnEmptyGrooveKeepsItsWallsOutOfTheGraph) {
  test::TemporaryFolder folder;
  const Joint j = joint(folder, {0, 0, 40}, {60, 100, 60});  // a plate on top, none in the groove
  EXPECT_EQ(j.geometry.parts[0].surfaces.size(), 7u);          // 6 outer faces (top split by the groove, merged) and the floor
  expect_areas(j.contact_areas, {2 * 20 * 100});
}

// A tube (radius 10 mm, a 48-gon: facets 1.31 mm wide, so curved) lying along x on a plate, one
// facet down. The contact is the band of facets within the 0.5 mm gap: the lowest and two on each
// side (turned by 7.5° and 15°, 0.085 and 0.34 mm above the plate; the next stand 0.76 mm above).
TEST(CadJoints, ATubeLyingOnAPlateTouchesItAlongItsLowestFacets) {
  test::TemporaryFolder folder;
  const double radius = 10.0, half_step = M_PI / 48.0;
  Eigen::Isometry3d lying = Eigen::Isometry3d::Identity();
  lying.translate(Eigen::Vector3d(0, 0, 10 + radius * std::cos(half_step)));
  lying.rotate(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));  // axis z → x, the facet on +x faces down
  const geometry::TriangleMesh tube = geometry::transformed(test::cylinder_mesh(radius, 100, 48, 8, 180.0 / 48), lying);
  const Joint j = two_parts(folder, test::box_mesh({-150, -60, 0}, {150, 60, 10}), tube, 0.5);
  const double facet_area = 2 * radius * std::sin(half_step) * 100;
  EXPECT_NEAR(total(j.contact_areas), 5 * facet_area, 1e-3);
  for (const auto& c : j.geometry.contacts) {
    EXPECT_NE(j.geometry.surfaces[static_cast<std::size_t>(c.surface_a)].curved,
              j.geometry.surfaces[static_cast<std::size_t>(c.surface_b)].curved);  // the tube's patches on the plate's face
    EXPECT_GE(c.gap_mm, 0.0);
    EXPECT_LE(c.gap_mm, 0.34);
  }
  EXPECT_EQ(geometry::contact_components(j.geometry), 1);
}

// A dowel (radius 4.95 mm, a 64-gon, 40 mm long) standing in the bore of a ring (radius 5 mm, a
// 24-gon, 20 mm high): the bore's walls are interior patches that the dowel touches all round, the
// 20 mm of its length inside — about 2π · 5 · 20 mm².
TEST(CadJoints, ADowelInABoreTouchesItAllRound) {
  test::TemporaryFolder folder;
  const Joint j = two_parts(folder, test::cylinder_mesh(15, 20, 24, 5), test::cylinder_mesh(4.95, 40, 64), 0.5);
  ASSERT_FALSE(j.contact_areas.empty());
  const double bore_area = 24 * 2 * 5 * std::sin(M_PI / 24) * 20;
  EXPECT_NEAR(total(j.contact_areas), bore_area, 0.05 * bore_area);
  for (const auto& c : j.geometry.contacts) {
    EXPECT_TRUE(j.geometry.surfaces[static_cast<std::size_t>(c.surface_a)].curved);
    EXPECT_TRUE(j.geometry.surfaces[static_cast<std::size_t>(c.surface_b)].curved);
  }
  EXPECT_EQ(geometry::contact_components(j.geometry), 1);
}

// With 1 mm of clearance (a dowel of radius 4) the bore is no contact at the default gap, and is
// one within 1.5 mm (a clearance fit).
TEST(CadJoints, ADowelWithClearanceTouchesOnlyWithinALargerGap) {
  test::TemporaryFolder a, b;
  EXPECT_TRUE(two_parts(a, test::cylinder_mesh(15, 20, 24, 5), test::cylinder_mesh(4, 40, 64), 0.5).contact_areas.empty());
  const Joint loose = two_parts(b, test::cylinder_mesh(15, 20, 24, 5), test::cylinder_mesh(4, 40, 64), 1.5);
  EXPECT_GT(total(loose.contact_areas), 0.5 * 24 * 2 * 5 * std::sin(M_PI / 24) * 20);
  EXPECT_EQ(geometry::contact_components(loose.geometry), 1);
}

}  // namespace
}  // namespace feasiflow
