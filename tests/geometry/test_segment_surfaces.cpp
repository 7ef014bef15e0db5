#include <gtest/gtest.h>

#include <algorithm>

#include "geometry/segment_surfaces.h"
#include "samples/catalog/part_catalog.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using geometry::Surface;

// The exterior surfaces of a mesh.
std::vector<Surface> exterior_surfaces(const geometry::TriangleMesh& mesh) { return geometry::segment_surfaces(mesh).exterior; }

// Cross-section of the catalog profile (mm²): 40×40 minus four T-slots (8×4.5 neck + 16×5 undercut)
// minus the 16-gon bore of radius 3.4.
const double kSlotArea = 8.0 * 4.5 + 16.0 * 5.0;
const double kBoreArea = 8.0 * 3.4 * 3.4 * std::sin(2.0 * M_PI / 16.0);
const double kProfileSectionArea = 1600.0 - 4.0 * kSlotArea - kBoreArea;

TEST(PlanarSurfaces, CubeHasSixSquareFaces) {
  const auto surfaces = exterior_surfaces(test::box_mesh({0, 0, 0}, {40, 40, 40}));
  ASSERT_EQ(surfaces.size(), 6u);
  for (const Surface& s : surfaces) {
    EXPECT_NEAR(s.area_mm2, 1600.0, 1e-9);
    EXPECT_NEAR(s.extents_mm.x(), 40.0, 1e-9);
    EXPECT_NEAR(s.extents_mm.y(), 40.0, 1e-9);
    EXPECT_NEAR(s.normal.cwiseAbs().maxCoeff(), 1.0, 1e-12);
    EXPECT_NEAR(s.normal.dot(s.centroid_mm - Eigen::Vector3d(20, 20, 20)), 20.0, 1e-9);  // outward
    EXPECT_NEAR(s.offset_mm, s.normal.dot(s.centroid_mm), 1e-9);
  }
}

TEST(PlanarSurfaces, BoxExtentsAreOrderedAndAxesOrthonormal) {
  const auto surfaces = exterior_surfaces(test::box_mesh({0, 0, 0}, {100, 30, 10}));
  ASSERT_EQ(surfaces.size(), 6u);
  EXPECT_NEAR(surfaces[0].area_mm2, 3000.0, 1e-9);  // largest first
  EXPECT_NEAR(surfaces[0].extents_mm.x(), 100.0, 1e-9);
  EXPECT_NEAR(surfaces[0].extents_mm.y(), 30.0, 1e-9);
  for (const Surface& s : surfaces) {
    EXPECT_NEAR(s.axis_u.dot(s.axis_v), 0.0, 1e-12);
    EXPECT_NEAR(s.axis_u.dot(s.normal), 0.0, 1e-12);
    EXPECT_NEAR(s.axis_v.norm(), 1.0, 1e-12);
  }
}

// The catalog profile has 6 surfaces: the 4 slotted long faces (each two strips on one plane,
// merged) and the 2 end caps. Slot walls, undercuts and bore facets are interior.
TEST(PlanarSurfaces, ProfileHasFourSlottedLongFacesAndTwoEndCaps) {
  const auto surfaces = exterior_surfaces(samples::make_profile_mesh(200.0));
  ASSERT_EQ(surfaces.size(), 6u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(surfaces[i].area_mm2, 200.0 * 32.0, 1e-6) << i;
    EXPECT_NEAR(surfaces[i].extents_mm.x(), 200.0, 1e-9);
    EXPECT_NEAR(surfaces[i].extents_mm.y(), 40.0, 1e-9);
    EXPECT_NEAR(std::abs(surfaces[i].normal.x()), 0.0, 1e-12);
    EXPECT_EQ(surfaces[i].triangles_mm.rows() / 3, 4);  // two strips of two triangles
  }
  for (int i = 4; i < 6; ++i) {
    EXPECT_NEAR(surfaces[i].area_mm2, kProfileSectionArea, 1e-6) << i;
    EXPECT_NEAR(std::abs(surfaces[i].normal.x()), 1.0, 1e-12);
    EXPECT_NEAR(std::abs(surfaces[i].offset_mm), 100.0, 1e-9);
  }
}

// The angle bracket has 8 surfaces: the L-shaped top and bottom, two outer faces, two inner faces,
// two leg ends.
TEST(PlanarSurfaces, AngleBracketHasEightFaces) {
  const auto surfaces = exterior_surfaces(samples::make_angle_bracket_mesh());
  ASSERT_EQ(surfaces.size(), 8u);
  std::vector<double> areas;
  for (const Surface& s : surfaces) areas.push_back(s.area_mm2);
  const std::vector<double> expected{1600, 1600, 1440, 1440, 304, 304, 160, 160};
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(areas[i], expected[i], 1e-6) << i;
}

TEST(PlanarSurfaces, SegmentationIsInvariantToFaceOrder) {
  geometry::TriangleMesh mesh = samples::make_profile_mesh(300.0);
  const auto before = exterior_surfaces(mesh);
  mesh.faces = mesh.faces.colwise().reverse().eval();
  const auto after = exterior_surfaces(mesh);
  ASSERT_EQ(before.size(), after.size());
  for (std::size_t i = 0; i < before.size(); ++i) {
    EXPECT_NEAR(before[i].area_mm2, after[i].area_mm2, 1e-9);
    EXPECT_NEAR((before[i].centroid_mm - after[i].centroid_mm).norm(), 0.0, 1e-9);
  }
}

// A 64-gon cylinder: its caps are planar, its wall (facets 0.49 mm wide, narrower than a planar
// surface may be) a few curved sectors of at most 50°, each with a horizontal mean normal, together
// the whole wall.
TEST(CurvedPatches, ACylinderIsTwoCapsAndAFewCurvedSectors) {
  const double radius = 5.0, height = 40.0;
  const auto surfaces = exterior_surfaces(test::cylinder_mesh(radius, height, 64));
  int planar = 0, curved = 0;
  double wall_area = 0.0;
  for (const Surface& s : surfaces) {
    if (!s.curved) {
      ++planar;
      EXPECT_NEAR(std::abs(s.normal.z()), 1.0, 1e-9);
      continue;
    }
    ++curved;
    wall_area += s.area_mm2;
    EXPECT_NEAR(s.normal.z(), 0.0, 1e-9);
    EXPECT_LE(s.extents_mm.y(), 2 * radius * std::sin(50.0 * M_PI / 180.0) + 1e-6);
  }
  EXPECT_EQ(planar, 2);
  EXPECT_GE(curved, 4);
  EXPECT_LE(curved, 8);
  EXPECT_NEAR(wall_area, 64 * 2 * radius * std::sin(M_PI / 64) * height, 1e-6);
}

// A bore's facets face the axis, where rays meet the other side: its patches are interior.
TEST(CurvedPatches, ABoreIsInteriorAndATubesWallExterior) {
  const geometry::SegmentedSurfaces tube = geometry::segment_surfaces(test::cylinder_mesh(15, 20, 64, 5));
  double bore_area = 0.0;
  for (const Surface& s : tube.interior) bore_area += s.curved ? s.area_mm2 : 0.0;
  EXPECT_NEAR(bore_area, 64 * 2 * 5 * std::sin(M_PI / 64) * 20, 1e-6);
  for (const Surface& s : tube.exterior) EXPECT_TRUE(!s.curved || std::abs(s.normal.z()) < 1e-9);
}

// A 100 × 40 × 20 mm block whose top is a 21 × 9 grid of vertices lifted by up to ±0.02 mm (the
// noise of a CAD tessellation written in single precision or re-meshed), every other face a grid
// too: still six planar faces, the noisy top one surface of 4000 mm².
geometry::TriangleMesh noisy_block() {
  const int nx = 21, ny = 9;
  const double length = 100, width = 40, height = 20;
  std::vector<Eigen::Vector3d> vertices;
  auto index = [&](int layer, int i, int j) { return layer * nx * ny + j * nx + i; };
  for (int layer = 0; layer < 2; ++layer) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const bool inner = layer == 1 && i > 0 && j > 0 && i < nx - 1 && j < ny - 1;
        const double noise = inner ? 0.02 * std::sin(12.9898 * i + 78.233 * j) : 0.0;
        vertices.emplace_back(length * i / (nx - 1), width * j / (ny - 1), layer * height + noise);
      }
    }
  }
  std::vector<Eigen::Vector3i> faces;
  for (int j = 0; j + 1 < ny; ++j) {
    for (int i = 0; i + 1 < nx; ++i) {
      faces.emplace_back(index(1, i, j), index(1, i + 1, j), index(1, i + 1, j + 1));  // top, up
      faces.emplace_back(index(1, i, j), index(1, i + 1, j + 1), index(1, i, j + 1));
      faces.emplace_back(index(0, i, j), index(0, i + 1, j + 1), index(0, i + 1, j));  // bottom, down
      faces.emplace_back(index(0, i, j), index(0, i, j + 1), index(0, i + 1, j + 1));
    }
  }
  // The walls: around the border counter-clockwise seen from above, each edge a quad down to the bottom.
  std::vector<std::pair<int, int>> border;
  for (int i = 0; i + 1 < nx; ++i) border.emplace_back(i, 0);
  for (int j = 0; j + 1 < ny; ++j) border.emplace_back(nx - 1, j);
  for (int i = nx - 1; i > 0; --i) border.emplace_back(i, ny - 1);
  for (int j = ny - 1; j > 0; --j) border.emplace_back(0, j);
  for (std::size_t k = 0; k < border.size(); ++k) {
    const auto [i0, j0] = border[k];
    const auto [i1, j1] = border[(k + 1) % border.size()];
    faces.emplace_back(index(0, i0, j0), index(0, i1, j1), index(1, i1, j1));
    faces.emplace_back(index(0, i0, j0), index(1, i1, j1), index(1, i0, j0));
  }
  return test::mesh_of(vertices, faces);
}

TEST(PlanarSurfaces, ANoisyTessellationMergesIntoItsFaces) {
  const geometry::TriangleMesh mesh = noisy_block();
  ASSERT_EQ(geometry::boundary_edge_count(mesh), 0);
  const auto surfaces = exterior_surfaces(mesh);
  ASSERT_EQ(surfaces.size(), 6u);
  for (const Surface& s : surfaces) EXPECT_FALSE(s.curved);
  EXPECT_NEAR(surfaces[0].area_mm2, 4000.0, 0.5);  // top and bottom, the largest
  EXPECT_NEAR(surfaces[1].area_mm2, 4000.0, 0.5);
  EXPECT_NEAR(std::abs(surfaces[0].normal.z()), 1.0, 1e-5);
}

// A gently curved plate (radius 2000 mm, 300 mm across, so its top bows 5.6 mm): no planar region may
// stray from its own plane by more than the growing tolerance, however far the growing runs.
TEST(PlanarSurfaces, AGentleCurveSplitsIntoRegionsWithinThePlaneTolerance) {
  const double radius = 2000.0, width = 300.0, length = 100.0, thickness = 10.0;
  const int steps = 600;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> faces;
  for (int i = 0; i <= steps; ++i) {
    const double a = (static_cast<double>(i) / steps - 0.5) * width / radius;
    for (const double r : {radius, radius - thickness}) {
      for (const double y : {0.0, length}) vertices.emplace_back(r * std::sin(a), y, r * std::cos(a) - radius);
    }
  }
  // Vertex (i, outer/inner, y) at 4i + 2·inner + y-index.
  const auto v = [](int i, int inner, int far) { return 4 * i + 2 * inner + far; };
  for (int i = 0; i < steps; ++i) {
    faces.emplace_back(v(i, 0, 0), v(i + 1, 0, 0), v(i + 1, 0, 1));  // outer, facing +z
    faces.emplace_back(v(i, 0, 0), v(i + 1, 0, 1), v(i, 0, 1));
    faces.emplace_back(v(i, 1, 0), v(i + 1, 1, 1), v(i + 1, 1, 0));  // inner, facing −z
    faces.emplace_back(v(i, 1, 0), v(i, 1, 1), v(i + 1, 1, 1));
    faces.emplace_back(v(i, 0, 0), v(i, 1, 0), v(i + 1, 1, 0));      // the sides at y = 0 and y = length
    faces.emplace_back(v(i, 0, 0), v(i + 1, 1, 0), v(i + 1, 0, 0));
    faces.emplace_back(v(i, 0, 1), v(i + 1, 0, 1), v(i + 1, 1, 1));
    faces.emplace_back(v(i, 0, 1), v(i + 1, 1, 1), v(i, 1, 1));
  }
  for (const int i : {0, steps}) {
    const bool left = i == 0;
    faces.emplace_back(v(i, 0, 0), left ? v(i, 0, 1) : v(i, 1, 0), left ? v(i, 1, 0) : v(i, 0, 1));
    faces.emplace_back(v(i, 1, 1), left ? v(i, 1, 0) : v(i, 0, 1), left ? v(i, 0, 1) : v(i, 1, 0));
  }
  const geometry::TriangleMesh mesh = test::mesh_of(vertices, faces);
  ASSERT_EQ(geometry::boundary_edge_count(mesh), 0);
  ASSERT_GT(geometry::enclosed_volume(mesh), 0.0);
  const geometry::SurfaceSegmentationOptions options;
  int bowed = 0;
  for (const Surface& s : geometry::segment_surfaces(mesh, options).exterior) {
    if (s.curved || std::abs(s.normal.z()) < 0.5) continue;
    ++bowed;
    for (Eigen::Index k = 0; k < s.triangles_mm.rows(); ++k) {
      const double distance = s.normal.dot(s.triangles_mm.row(k).transpose()) - s.offset_mm;
      EXPECT_LE(std::abs(distance), options.max_plane_distance_mm + options.coplanar_offset_mm) << "surface of " << s.area_mm2 << " mm²";
    }
  }
  EXPECT_GE(bowed, 4);  // 5.6 mm of bow in 0.05 mm plane steps cannot be one or two regions
}

TEST(PlanarSurfaces, SamplesLieOnTheSurface) {
  const auto surfaces = exterior_surfaces(test::box_mesh({0, 0, 0}, {40, 20, 10}));
  for (const Surface& s : surfaces) {
    const Eigen::MatrixX3d samples = geometry::sample_surface(s, 5.0);
    ASSERT_GT(samples.rows(), 4);
    for (Eigen::Index i = 0; i < samples.rows(); ++i) {
      const Eigen::Vector3d p = samples.row(i).transpose();
      EXPECT_NEAR(s.normal.dot(p), s.offset_mm, 1e-9);
      EXPECT_LE(std::abs((p - s.rectangle_center_mm).dot(s.axis_u)), s.extents_mm.x() / 2 + 1e-9);
      EXPECT_LE(std::abs((p - s.rectangle_center_mm).dot(s.axis_v)), s.extents_mm.y() / 2 + 1e-9);
    }
  }
}

}  // namespace
}  // namespace feasiflow
