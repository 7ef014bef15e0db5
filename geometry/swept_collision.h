// SweptCollisionChecker: collision queries between rigid solids moving along straight lines, for
// the assembly planner. A solid translated by s·motion (s ∈ [0, 1]) from its pose hits an
// obstacle when the two overlap by more than the touching tolerance anywhere along the way:
// surfaces that only touch (face-to-face contact, sliding along a contact) do not count.
//
// Method (exact for translations): both solids are shrunk by half the tolerance (every face moved
// inward); the moving solid's swept volume is the union of the prisms its triangles sweep, and it
// hits the obstacle when a prism's boundary crosses the obstacle's surface (FCL BVH
// triangle–triangle tests) or the obstacle lies inside a prism (point test). FCL stays inside this
// module's .cpp.
#pragma once

#include <Eigen/Geometry>
#include <memory>

#include "geometry/triangle_mesh.h"

namespace feasiflow::geometry {

class SweptCollisionChecker {
 public:
  explicit SweptCollisionChecker(double touch_tolerance_mm = 0.2);
  ~SweptCollisionChecker();
  SweptCollisionChecker(const SweptCollisionChecker&) = delete;
  SweptCollisionChecker& operator=(const SweptCollisionChecker&) = delete;

  // Registers a closed, outward-oriented solid given in its own frame (mm); returns its id.
  int add_solid(const TriangleMesh& mesh);

  // Does solid `moving` at moving_pose, translated by s·motion_mm (world frame) for s ∈ [0, 1],
  // overlap solid `obstacle` at obstacle_pose by more than the tolerance? motion_mm may be zero
  // (a static overlap test). Swept volumes are cached per (solid, motion in the solid's frame), and
  // answers per exact query (solids, poses and motion, bit for bit): designs that differ in one
  // part's pose re-test only that part's pairs. The answer memo is cleared past
  // kMaxMemoisedAnswers, so memory stays bounded; answers never depend on what it holds.
  static constexpr std::size_t kMaxMemoisedAnswers = 200000;
  bool sweep_hits(int moving, const Eigen::Isometry3d& moving_pose, const Eigen::Vector3d& motion_mm,
                  int obstacle, const Eigen::Isometry3d& obstacle_pose);

  // World-frame axis-aligned bounds of solid at pose swept by motion (for cheap rejection).
  Eigen::AlignedBox3d swept_bounds(int solid, const Eigen::Isometry3d& pose, const Eigen::Vector3d& motion_mm) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Moves every face of a closed mesh inward by distance_mm: each vertex moves by the least-squares
// solution of n·δ = −distance over the distinct planes of its incident faces (exact where at most
// three planes meet, as at the corners of boxes and extrusions).
TriangleMesh shrunk(const TriangleMesh& mesh, double distance_mm);

}  // namespace feasiflow::geometry
