#include <gtest/gtest.h>

#include <cmath>

#include "geometry/segment_surfaces.h"
#include "geometry/surface_contacts.h"
#include "geometry/surface_distances.h"
#include "samples/catalog/part_catalog.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using geometry::Surface;

// The exterior surfaces of a mesh.
std::vector<Surface> exterior_surfaces(const geometry::TriangleMesh& mesh) { return geometry::segment_surfaces(mesh).exterior; }

struct TwoParts {
  std::vector<Surface> surfaces;
  std::vector<int> part;
};

// Surfaces of a 40 mm cube at the origin and of a second cube placed by pose.
TwoParts two_cubes(const Eigen::Isometry3d& second) {
  const geometry::TriangleMesh cube = test::box_mesh({0, 0, 0}, {40, 40, 40});
  TwoParts out;
  for (const Surface& s : exterior_surfaces(cube)) {
    out.surfaces.push_back(s);
    out.part.push_back(0);
  }
  for (const Surface& s : exterior_surfaces(cube)) {
    out.surfaces.push_back(geometry::transformed(s, second));
    out.part.push_back(1);
  }
  return out;
}

Eigen::Isometry3d translation(double x, double y, double z) {
  return Eigen::Isometry3d(Eigen::Translation3d(x, y, z));
}

TEST(SurfaceContacts, CubesFaceToFaceTouchOnTheirWholeFace) {
  const TwoParts parts = two_cubes(translation(40, 0, 0));
  const auto contacts = geometry::find_surface_contacts(parts.surfaces, parts.part);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_NEAR(contacts[0].area_mm2, 1600.0, 1e-9);
  EXPECT_NEAR(contacts[0].gap_mm, 0.0, 1e-12);
  EXPECT_NEAR(parts.surfaces[contacts[0].surface_a].normal.x(), 1.0, 1e-12);
}

TEST(SurfaceContacts, CubesTwoMillimetresApartDoNotTouchAndAreTwoApart) {
  const TwoParts parts = two_cubes(translation(42, 0, 0));
  EXPECT_TRUE(geometry::find_surface_contacts(parts.surfaces, parts.part).empty());
  const auto distances = geometry::surface_distances(parts.surfaces, parts.part);
  double closest = 1e9;
  for (const auto& d : distances) closest = std::min(closest, d.min_mm);
  EXPECT_NEAR(closest, 2.0, 1e-4);
  // The facing pair: every sample of one face is 2 mm from the other face.
  for (const auto& d : distances) {
    const Surface& a = parts.surfaces[d.surface_a];
    const Surface& b = parts.surfaces[d.surface_b];
    if (a.normal.x() > 0.99 && b.normal.x() < -0.99) {
      EXPECT_NEAR(d.mean_mm, 2.0, 1e-4);
    }
  }
}

TEST(SurfaceContacts, GapWithinToleranceIsAContact) {
  const TwoParts parts = two_cubes(translation(40.3, 0, 0));
  const auto contacts = geometry::find_surface_contacts(parts.surfaces, parts.part);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_NEAR(contacts[0].gap_mm, 0.3, 1e-9);
  geometry::ContactOptions tight;
  tight.max_gap_mm = 0.1;
  EXPECT_TRUE(geometry::find_surface_contacts(parts.surfaces, parts.part, tight).empty());
}

TEST(SurfaceContacts, OffsetCubesOverlapOnARectangle) {
  const TwoParts parts = two_cubes(translation(40, 10, -15));
  const auto contacts = geometry::find_surface_contacts(parts.surfaces, parts.part);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_NEAR(contacts[0].area_mm2, 30.0 * 25.0, 1e-9);
}

// Rotated 45° about the contact normal around the face centre: the overlap of two equal squares
// is a regular octagon with inradius 20 mm, area 8·20²·tan(π/8).
TEST(SurfaceContacts, CubeRotated45DegreesOverlapsOnAnOctagon) {
  const Eigen::Isometry3d pose = translation(40, 20, 20) *
                                 Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitX()) *
                                 translation(0, -20, -20);
  const TwoParts parts = two_cubes(pose);
  const auto contacts = geometry::find_surface_contacts(parts.surfaces, parts.part);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_NEAR(contacts[0].area_mm2, 8.0 * 400.0 * std::tan(M_PI / 8), 1e-6);
}

TEST(SurfaceContacts, SurfacesOfOnePartNeverTouch) {
  const TwoParts parts = two_cubes(translation(40, 0, 0));
  const std::vector<int> one_part(parts.surfaces.size(), 0);
  EXPECT_TRUE(geometry::find_surface_contacts(parts.surfaces, one_part).empty());
  EXPECT_TRUE(geometry::surface_distances(parts.surfaces, one_part).empty());
}

// Two 300 mm slot profiles end to end, as a generated design places them (the second turned half
// a turn): their end faces, a triangulated 40 × 40 mm slot section, coincide. Clipping coincident
// triangles meets nearly collinear edges, where the crossing once came out 0/0 and the contact's
// area NaN.
TEST(SurfaceContacts, ProfilesEndToEndTouchOnTheirWholeEndFaces) {
  const geometry::TriangleMesh profile = samples::make_profile_mesh(300);
  Eigen::Isometry3d first = Eigen::Isometry3d::Identity(), second = Eigen::Isometry3d::Identity();
  first.linear() << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  second.linear() << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  second.translation() = Eigen::Vector3d(0, 300, 0);
  TwoParts parts;
  for (const auto& [pose, part] : {std::make_pair(first, 0), std::make_pair(second, 1)}) {
    for (const Surface& s : exterior_surfaces(profile)) {
      parts.surfaces.push_back(geometry::transformed(s, pose));
      parts.part.push_back(part);
    }
  }
  const auto contacts = geometry::find_surface_contacts(parts.surfaces, parts.part);
  ASSERT_EQ(contacts.size(), 1u);
  const Surface& end_face = parts.surfaces[static_cast<std::size_t>(contacts[0].surface_a)];
  EXPECT_NEAR(end_face.centroid_mm.y(), 150.0, 1e-9);
  EXPECT_TRUE(std::isfinite(contacts[0].area_mm2));
  EXPECT_NEAR(contacts[0].area_mm2, end_face.area_mm2, 1e-6 * end_face.area_mm2);
}

// With a memo, across designs where one cube moves about the other, the contacts are those found
// without one, also when the memo is cleared on the way.
TEST(SurfaceContacts, TheMemoGivesTheContactsOfAFreshSearch) {
  geometry::SurfaceContactMemo memo(40);
  const std::vector<Eigen::Isometry3d> poses{translation(40, 0, 0), translation(40, 10, 0), translation(0, 0, 40),
                                             translation(40, 0, 0), translation(20, 20, 40), translation(0, 0, 40)};
  for (int round = 0; round < 2; ++round) {
    for (const Eigen::Isometry3d& pose : poses) {
      const TwoParts parts = two_cubes(pose);
      std::vector<geometry::SurfaceKey> keys;
      for (std::size_t i = 0; i < parts.surfaces.size(); ++i) {
        geometry::SurfaceKey key;
        key.index = static_cast<int>(i % 6);
        const Eigen::Isometry3d placed = parts.part[i] == 0 ? Eigen::Isometry3d::Identity() : pose;
        const Eigen::Matrix<double, 3, 4> m = placed.affine();
        std::copy(m.data(), m.data() + 12, key.pose.begin());
        keys.push_back(key);
      }
      const auto fresh = geometry::find_surface_contacts(parts.surfaces, parts.part);
      const auto memoised = geometry::find_surface_contacts(parts.surfaces, parts.part, {}, keys, memo);
      ASSERT_EQ(memoised.size(), fresh.size());
      for (std::size_t c = 0; c < fresh.size(); ++c) {
        EXPECT_EQ(memoised[c].surface_a, fresh[c].surface_a);
        EXPECT_EQ(memoised[c].surface_b, fresh[c].surface_b);
        EXPECT_EQ(memoised[c].area_mm2, fresh[c].area_mm2);
        EXPECT_EQ(memoised[c].gap_mm, fresh[c].gap_mm);
      }
    }
  }
}

TEST(SurfaceDistances, RadiusLimitsThePairs) {
  const TwoParts parts = two_cubes(translation(140, 0, 0));  // 100 mm gap
  geometry::DistanceOptions options;
  options.radius_mm = 99.0;
  EXPECT_TRUE(geometry::surface_distances(parts.surfaces, parts.part, options).empty());
  options.radius_mm = 101.0;
  const auto distances = geometry::surface_distances(parts.surfaces, parts.part, options);
  ASSERT_FALSE(distances.empty());
  for (const auto& d : distances) EXPECT_GE(d.min_mm, 100.0 - 1e-4);
}

}  // namespace
}  // namespace feasiflow
