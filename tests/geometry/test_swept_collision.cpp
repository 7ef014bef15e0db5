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

// Two bars crossing like a plus sign: no corner of either lies inside the other, only their
// surfaces cross.
TEST_F(SweptCollision, BarsCrossingWithNoCornerInsideAreAHit) {
  const int along_x = checker.add_solid(test::box_mesh({0, 95, 0}, {200, 105, 10}));
  const int along_y = checker.add_solid(test::box_mesh({95, 0, 0}, {105, 200, 10}));
  EXPECT_TRUE(checker.sweep_hits(along_y, at(0, 0, 20), Eigen::Vector3d(0, 0, -20), along_x, at(0, 0, 0)));
  EXPECT_FALSE(checker.sweep_hits(along_y, at(0, 0, 20), Eigen::Vector3d(0, 0, 80), along_x, at(0, 0, 0)));
}

// Answers are memoised per exact query: asked again after other queries, each is what a fresh
// checker answers.
TEST(SweptCollisionMemo, RepeatedQueriesGetTheFreshAnswers) {
  SweptCollisionChecker reused{0.2};
  const int cube = reused.add_solid(test::box_mesh({0, 0, 0}, {40, 40, 40}));
  std::vector<std::pair<Eigen::Isometry3d, Eigen::Vector3d>> queries;
  for (double x : {-60.0, -39.0, 0.0, 20.0, 39.9, 40.0}) {
    for (const Eigen::Vector3d& motion : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 100), Eigen::Vector3d(150, 0, 0)}) {
      queries.emplace_back(at(x, 0, 0), motion);
    }
  }
  for (int round = 0; round < 2; ++round) {
    for (const auto& [pose, motion] : queries) {
      SweptCollisionChecker fresh{0.2};
      const int fresh_cube = fresh.add_solid(test::box_mesh({0, 0, 0}, {40, 40, 40}));
      EXPECT_EQ(reused.sweep_hits(cube, pose, motion, cube, at(0, 0, 0)), fresh.sweep_hits(fresh_cube, pose, motion, fresh_cube, at(0, 0, 0)));
    }
  }
}

TEST_F(SweptCollision, PosesAreRespected) {
  const Eigen::Isometry3d turned = at(100, 0, 0) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  // The cube turned about z occupies x ∈ [60, 100]: touching a cube at [20, 60], hit by one at [30, 70].
  EXPECT_FALSE(checker.sweep_hits(cube, turned, Eigen::Vector3d(0, 0, 100), cube, at(20, 0, 0)));
  EXPECT_TRUE(checker.sweep_hits(cube, turned, Eigen::Vector3d(0, 0, 100), cube, at(30, 0, 0)));
}

}  // namespace
}  // namespace feasiflow
