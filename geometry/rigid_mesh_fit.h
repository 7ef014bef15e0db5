// rigid_mesh_fit: is one mesh another moved rigidly, and by which motion? Used to give an imported
// CAD part the catalog type whose mesh it is (match_catalog_types).
#pragma once

#include <Eigen/Geometry>
#include <limits>
#include <memory>

#include "geometry/triangle_mesh.h"

namespace feasiflow::geometry {

struct RigidFit {
  Eigen::Isometry3d reference_to_mesh = Eigen::Isometry3d::Identity();  // mesh ≈ reference_to_mesh · reference (mm)
  // The largest distance (mm) from a sample of either surface, moved by the fit, to the other
  // surface (a symmetric Hausdorff distance on the samples); +∞ when the two differ in area or
  // extent by more than a tenth, so that no motion can bring them together.
  double deviation_mm = std::numeric_limits<double>::infinity();
};

// A mesh prepared for rigid comparison: its surface samples (every vertex and an even, area-weighted
// spread of surface points), its shell moments (area, centroid, principal axes) and a closest-point
// tree over its triangles. Built once per mesh, compared with many.
class RigidShape {
 public:
  explicit RigidShape(const TriangleMesh& mesh);  // mesh in mm, at least one triangle of non-zero area
  ~RigidShape();
  RigidShape(RigidShape&&) noexcept;
  RigidShape& operator=(RigidShape&&) noexcept;

  double area_mm2() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  friend RigidFit fit_rigidly(const RigidShape& mesh, const RigidShape& reference, double good_enough_mm);
};

// Inputs: mesh and reference, prepared shapes (mm); good_enough_mm, a deviation at which to stop
// looking for a closer fit (0: look at every start).
// Output: the proper rigid motion (rotation det +1, no mirror, no scale) that brings reference
// closest to mesh, and its deviation. Found by aligning principal axes (every signed permutation;
// turns in 15° steps about the axes whose moments are within 5 % of each other, and rotations
// spread over all of them where all three are, so that square sections, cubes and turned parts
// are tried at every angle), ranking the starts by mean squared distance and refining the best
// eight by iterative closest points (point to point, then point to plane).
RigidFit fit_rigidly(const RigidShape& mesh, const RigidShape& reference, double good_enough_mm = 0.0);

}  // namespace feasiflow::geometry
