#include <gtest/gtest.h>

#include "geometry/assembly_checks.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

geometry::AssemblyGeometry geometry_of(const geometry::Assembly& a, geometry::SegmentedMeshCache& cache) {
  return geometry::derive_assembly_geometry(a, cache);
}

TEST(AssemblyChecks, ContactComponents) {
  geometry::SegmentedMeshCache cache;
  const geometry::Assembly l_joint = geometry::read_assembly(test::sample_design("l_joint"));
  EXPECT_EQ(geometry::contact_components(geometry_of(l_joint, cache)), 1);
  EXPECT_EQ(geometry::contact_components(geometry_of(geometry::read_assembly(test::sample_design("floating_part")), cache)), 2);
  EXPECT_EQ(geometry::contact_components(geometry_of(geometry::moved(l_joint, 0, {0, -300}), cache)), 2);
}

// The second profile moved onto the first one's place overlaps it; the checker that keeps its
// collision models agrees with the one-off test on every design.
TEST(AssemblyChecks, InterpenetrationIsDetected) {
  geometry::SegmentedMeshCache cache;
  const geometry::Assembly l_joint = geometry::read_assembly(test::sample_design("l_joint"));
  const geometry::Assembly overlapping =
      geometry::moved(l_joint, 1, l_joint.parts[0].pose.translation().head<2>() - l_joint.parts[1].pose.translation().head<2>());
  const geometry::Assembly touching_moved = geometry::moved(l_joint, 2, {0, 5});  // the bracket slides along both faces
  geometry::InterpenetrationChecker checker(0.2);
  for (const auto* a : {&l_joint, &overlapping, &touching_moved}) {
    const auto g = geometry_of(*a, cache);
    EXPECT_EQ(checker.parts_interpenetrate(g), geometry::parts_interpenetrate(g, 0.2));
  }
  EXPECT_FALSE(geometry::parts_interpenetrate(geometry_of(l_joint, cache), 0.2));
  EXPECT_TRUE(geometry::parts_interpenetrate(geometry_of(overlapping, cache), 0.2));
}

}  // namespace
}  // namespace feasiflow
