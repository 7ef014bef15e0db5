// What the Table 1 evaluation needs of each design of a split, measured design by design: each
// model's score (log q or its near-miss ratio), the first model's embedding and GRACE sequencing score, the design statistics,
// and for the train split the embeddings of the designs' near-misses (samples::perturbed_designs). Any block of a split that starts at a multiple of graph::kEmbeddingBatchDesigns (an
// MPI rank's) can be measured apart, and the blocks joined in order are bit for bit the split
// measured at once; the classifiers are then fitted and scored on the joined numbers
// (evaluate_measurements in table1_experiment.h).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "analysis/model/feasibility_model.h"
#include "common/part_types.h"
#include "graph/planner/robot_config.h"
#include "samples/dataset/dataset_reading.h"

namespace feasiflow::analysis {

struct DesignMeasurements {
  std::vector<samples::ManifestRow> rows;  // the designs, in order
  Eigen::MatrixXd embeddings;              // [designs, d] by the first model's encoder
  Eigen::MatrixXd background;              // [near-misses, d] of the designs, by that encoder ([0, 0] if not asked for)
  // The rest only when measured in full (val and test; the train split needs the embeddings alone):
  std::vector<std::vector<double>> model_scores;  // [models][designs] each model's score (log q or its near-miss ratio)
  std::vector<double> sequencing;          // [designs] GRACE sequencing score, the first model's encoder
  Eigen::MatrixXd statistics;              // [designs, statistics] samples::design_statistics ([designs, 0] if not)
};

// The measurements of designs by models (at least one); full: everything, else the embeddings;
// with background_variants > 0 also the embeddings of up to that many near-misses of each design,
// their geometry derived with geometry (the designs' own options).
DesignMeasurements measure_designs(const std::vector<const FeasibilityModel*>& models, const std::vector<samples::LoadedAssembly>& designs,
                                   const graph::RobotConfig& robot, const common::PartCatalog& catalog, bool full, int background_variants = 0,
                                   const geometry::GeometryOptions& geometry = {});

// Blocks of one split, in order, as one.
DesignMeasurements join_measurements(const std::vector<DesignMeasurements>& blocks);

// Bytes that carry a block between processes (CBOR, every double bit for bit), and back. Throws
// std::runtime_error on bytes that are no such block.
std::string measurements_to_bytes(const DesignMeasurements& m);
DesignMeasurements measurements_from_bytes(const std::string& bytes);

}  // namespace feasiflow::analysis
