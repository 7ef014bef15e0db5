#include <gtest/gtest.h>

#include <algorithm>

#include "geometry/segment_planar_surfaces.h"
#include "samples/catalog/part_catalog.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using geometry::PlanarSurface;
using geometry::segment_planar_surfaces;

// Cross-section of the catalog profile (mm²): 40×40 minus four T-slots (8×4.5 neck + 16×5 undercut)
// minus the 16-gon bore of radius 3.4.
const double kSlotArea = 8.0 * 4.5 + 16.0 * 5.0;
const double kBoreArea = 8.0 * 3.4 * 3.4 * std::sin(2.0 * M_PI / 16.0);
const double kProfileSectionArea = 1600.0 - 4.0 * kSlotArea - kBoreArea;

TEST(PlanarSurfaces, CubeHasSixSquareFaces) {
  const auto surfaces = segment_planar_surfaces(test::box_mesh({0, 0, 0}, {40, 40, 40}));
  ASSERT_EQ(surfaces.size(), 6u);
  for (const PlanarSurface& s : surfaces) {
    EXPECT_NEAR(s.area_mm2, 1600.0, 1e-9);
    EXPECT_NEAR(s.extents_mm.x(), 40.0, 1e-9);
    EXPECT_NEAR(s.extents_mm.y(), 40.0, 1e-9);
    EXPECT_NEAR(s.normal.cwiseAbs().maxCoeff(), 1.0, 1e-12);
    EXPECT_NEAR(s.normal.dot(s.centroid_mm - Eigen::Vector3d(20, 20, 20)), 20.0, 1e-9);  // outward
    EXPECT_NEAR(s.offset_mm, s.normal.dot(s.centroid_mm), 1e-9);
  }
}

TEST(PlanarSurfaces, BoxExtentsAreOrderedAndAxesOrthonormal) {
  const auto surfaces = segment_planar_surfaces(test::box_mesh({0, 0, 0}, {100, 30, 10}));
  ASSERT_EQ(surfaces.size(), 6u);
  EXPECT_NEAR(surfaces[0].area_mm2, 3000.0, 1e-9);  // largest first
  EXPECT_NEAR(surfaces[0].extents_mm.x(), 100.0, 1e-9);
  EXPECT_NEAR(surfaces[0].extents_mm.y(), 30.0, 1e-9);
  for (const PlanarSurface& s : surfaces) {
    EXPECT_NEAR(s.axis_u.dot(s.axis_v), 0.0, 1e-12);
    EXPECT_NEAR(s.axis_u.dot(s.normal), 0.0, 1e-12);
    EXPECT_NEAR(s.axis_v.norm(), 1.0, 1e-12);
  }
}

// The catalog profile has 6 surfaces: the 4 slotted long faces (each two strips on one plane,
// merged) and the 2 end caps. Slot walls, undercuts and bore facets are interior.
TEST(PlanarSurfaces, ProfileHasFourSlottedLongFacesAndTwoEndCaps) {
  const auto surfaces = segment_planar_surfaces(samples::make_profile_mesh(200.0));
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
  const auto surfaces = segment_planar_surfaces(samples::make_angle_bracket_mesh());
  ASSERT_EQ(surfaces.size(), 8u);
  std::vector<double> areas;
  for (const PlanarSurface& s : surfaces) areas.push_back(s.area_mm2);
  const std::vector<double> expected{1600, 1600, 1440, 1440, 304, 304, 160, 160};
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(areas[i], expected[i], 1e-6) << i;
}

TEST(PlanarSurfaces, SegmentationIsInvariantToFaceOrder) {
  geometry::TriangleMesh mesh = samples::make_profile_mesh(300.0);
  const auto before = segment_planar_surfaces(mesh);
  mesh.faces = mesh.faces.colwise().reverse().eval();
  const auto after = segment_planar_surfaces(mesh);
  ASSERT_EQ(before.size(), after.size());
  for (std::size_t i = 0; i < before.size(); ++i) {
    EXPECT_NEAR(before[i].area_mm2, after[i].area_mm2, 1e-9);
    EXPECT_NEAR((before[i].centroid_mm - after[i].centroid_mm).norm(), 0.0, 1e-9);
  }
}

TEST(PlanarSurfaces, SamplesLieOnTheSurface) {
  const auto surfaces = segment_planar_surfaces(test::box_mesh({0, 0, 0}, {40, 20, 10}));
  for (const PlanarSurface& s : surfaces) {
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
