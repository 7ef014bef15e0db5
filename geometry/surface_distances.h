// surface_distances: distances between planar surfaces of different parts, on sampled point clouds.
#pragma once

#include <vector>

#include "geometry/surface.h"

namespace feasiflow::geometry {

struct SurfaceDistance {
  int surface_a = -1;   // index into the surface list, surface_a < surface_b
  int surface_b = -1;
  double min_mm = 0.0;  // smallest distance between the two point samples
  double mean_mm = 0.0; // mean distance from the samples of the surface with fewer samples (on a
                        // tie the smaller, then the one with the smaller centroid) to their
                        // nearest samples on the other: independent of the parts' order
};

struct DistanceOptions {
  double radius_mm = 100.0;        // pairs farther apart than this are not reported
  double sample_spacing_mm = 10.0;  // grid spacing of the point samples (corners always included)…
  // …but coarser on surfaces so large that they would get more samples than this (beams metres
  // long, a tiny spacing), so that the cost stays bounded whatever the size.
  double max_samples_per_surface = 400;
};

// Inputs: surfaces (world frame, mm); part_of_surface[i], the part of surface i; only_part, when
// not −1, the part every reported pair must include (a pair's distance depends on its two surfaces
// alone, so the pairs of a moved part can be found again without the others).
// Output: every pair of surfaces of different parts whose sampled min distance is ≤ radius_mm,
// computed with FLANN k-d trees (exact) over the samples of sample_surface() (spacing enlarged to
// keep within max_samples_per_surface). Sorted by (a, b).
std::vector<SurfaceDistance> surface_distances(const std::vector<Surface>& surfaces,
                                               const std::vector<int>& part_of_surface,
                                               const DistanceOptions& options = {}, int only_part = -1);

}  // namespace feasiflow::geometry
