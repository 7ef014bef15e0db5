#include <gtest/gtest.h>

#include "geometry/swept_collision.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using geometry::SweptCollisionChecker;

Eigen::Isometry3d at(double x, double y, double z) { return Eigen::Isometry3d(Eigen::Translation3d(x, y, z)); }

TEST(Shrunk, BoxFacesMoveInwardByTheDistance) {
  const geometry::TriangleMesh box = geometry::shrunk(test::box_mesh({0, 0, 0}, {10, 20, 30}), 0.5);
  EXPECT_TRUE(box.vertices_mm.colwise().minCoeff().isApprox(Eigen::RowVector3d(0.5, 0.5, 0.5)));
  EXPECT_TRUE(box.vertices_mm.colwise().maxCoeff().isApprox(Eigen::RowVector3d(9.5, 19.5, 29.5)));
}

class SweptCollision : public ::testing::Test {
 protected:
  SweptCollisionChecker checker{0.2};
  int cube = checker.add_solid(test::box_mesh({0, 0, 0}, {40, 40, 40}));
  int slab = checker.add_solid(test::box_mesh({0, 0, 0}, {200, 200, 10}));
  int pebble = checker.add_solid(test::box_mesh({0, 0, 0}, {5, 5, 5}));
};

TEST_F(SweptCollision, TouchingIsNotAHit) {
  EXPECT_FALSE(checker.sweep_hits(cube, at(40, 0, 0), Eigen::Vector3d::Zero(), cube, at(0, 0, 0)));
  // Sliding down along the contact face.
  EXPECT_FALSE(checker.sweep_hits(cube, at(40, 0, 0), Eigen::Vector3d(0, 0, 150), cube, at(0, 0, 0)));
  // A static overlap deeper than the tolerance is a hit.
  EXPECT_TRUE(checker.sweep_hits(cube, at(39, 0, 0), Eigen::Vector3d::Zero(), cube, at(0, 0, 0)));
}

TEST_F(SweptCollision, PassingThroughIsAHit) {
  // Comes from +x, 150 mm away, through the cube at the origin to rest beside it on the far side.
  EXPECT_TRUE(checker.sweep_hits(cube, at(-40, 0, 0), Eigen::Vector3d(150, 0, 0), cube, at(0, 0, 0)));
  // The same line, but 0.1 mm clear above.
  EXPECT_FALSE(checker.sweep_hits(cube, at(-40, 0, 40.1), Eigen::Vector3d(150, 0, 0), cube, at(0, 0, 0)));
  // Stops short of the cube.
  EXPECT_FALSE(checker.sweep_hits(cube, at(-200, 0, 0), Eigen::Vector3d(-150, 0, 0), cube, at(0, 0, 0)));
}

// A large slab coming down from above over a small part: no slab edge crosses the pebble, the
// pebble lies wholly inside the swept volume.
TEST_F(SweptCollision, ObstacleInsideTheSweptVolumeIsAHit) {
  EXPECT_TRUE(checker.sweep_hits(slab, at(0, 0, 20), Eigen::Vector3d(0, 0, 100), pebble, at(50, 50, 60)));
  EXPECT_FALSE(checker.sweep_hits(slab, at(0, 0, 20), Eigen::Vector3d(0, 0, 100), pebble, at(50, 50, 0)));
}

TEST_F(SweptCollision, PosesAreRespected) {
  const Eigen::Isometry3d turned = at(100, 0, 0) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  // The cube turned about z occupies x ∈ [60, 100]: touching a cube at [20, 60], hit by one at [30, 70].
  EXPECT_FALSE(checker.sweep_hits(cube, turned, Eigen::Vector3d(0, 0, 100), cube, at(20, 0, 0)));
  EXPECT_TRUE(checker.sweep_hits(cube, turned, Eigen::Vector3d(0, 0, 100), cube, at(30, 0, 0)));
}

}  // namespace
}  // namespace feasiflow
