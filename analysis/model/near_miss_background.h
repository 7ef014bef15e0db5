// The background of the near-miss ratio (FeasibilityModel::near_miss_ratio, the evaluate row of the
// same name): the GRACE embeddings of near-misses of feasible designs — each with one part moved
// 5, 10 or 20 mm in the table plane, kept where it still holds together and no parts overlap
// (samples::perturbed_designs; the generator's geometry checks, no planner label).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "geometry/assembly.h"
#include "geometry/assembly_geometry.h"
#include "graph/encoder/grace_model.h"

namespace feasiflow::analysis {

// Near-misses per feasible train design (train-flow's and evaluate's default).
constexpr int kNearMissVariants = 4;

// The embeddings ([m, d], design by design in input order) of up to `variants` near-misses of each
// design, their parts refused when they overlap by more than touch_tolerance_mm (the robot's) and
// their geometry derived with geometry (the designs' own options). The near-misses of each group of
// graph::kEmbeddingBatchDesigns designs are embedded apart, so a block of whole groups gives the
// rows the whole list gives for it (the ranks of evaluate agree with one process).
Eigen::MatrixXd near_miss_embeddings(const graph::GraceModel& encoder, const std::vector<const geometry::Assembly*>& designs, int variants,
                                     double touch_tolerance_mm, const geometry::GeometryOptions& geometry = {});
// The same near-misses embedded by each encoder (one matrix per encoder, in order; their rows are
// the same designs): the near-misses' geometry is derived once, not once per encoder.
std::vector<Eigen::MatrixXd> near_miss_embeddings(const std::vector<const graph::GraceModel*>& encoders,
                                                  const std::vector<const geometry::Assembly*>& designs, int variants, double touch_tolerance_mm,
                                                  const geometry::GeometryOptions& geometry = {});

}  // namespace feasiflow::analysis
