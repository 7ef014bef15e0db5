// Near-misses of designs: each design with one part moved a few mm in the table plane (the moves
// of samples::single_part_moves), kept where the design still holds together (one contact
// component) and no parts overlap — the geometry checks the generator applies, and no planner
// label. Their embeddings are the background density of a likelihood-ratio score: typical of
// feasible designs and untypical of their near-misses.
#pragma once

#include <cstdint>
#include <vector>

#include "geometry/assembly.h"
#include "geometry/assembly_geometry.h"
#include "graph/grace_features.h"

namespace feasiflow::samples {

struct PerturbationOptions {
  int variants = 4;                                 // near-misses kept per design (at most)
  std::vector<double> moves_mm = {5, 10, 20};       // the distances a part is moved by
  double touch_tolerance_mm = 0.2;                  // parts overlapping by more are refused (the robot's)
  std::uint64_t seed = 1;
  geometry::GeometryOptions geometry;               // how their geometry is derived (as the designs')
};

// The GRACE graphs of up to options.variants near-misses of each design, design by design in input
// order. Which moves a design gets depends on the seed and its name alone (not on its position or
// the thread count), so any block of a list gives the same graphs as the whole list. On all cores.
std::vector<graph::GraceGraph> perturbed_designs(const std::vector<const geometry::Assembly*>& designs, const PerturbationOptions& options);

}  // namespace feasiflow::samples
