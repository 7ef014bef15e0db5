// Training a feasibility model on a data set, as train-flow and the Table 1 experiment do it: one
// encoder's model (the flows' layer search, the domain, what the model records of its data, the
// near-miss ratio when asked), and the best of several encoders' models by the val AUROC of their
// score.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/model/feasibility_model.h"
#include "common/part_types.h"
#include "flow/flow_model.h"
#include "geometry/assembly_geometry.h"
#include "graph/encoder/grace_model.h"
#include "graph/planner/robot_config.h"
#include "samples/dataset/dataset_reading.h"

namespace feasiflow::analysis {

// How the flows are trained: the configuration (its base among it), the coupling-block counts
// searched, the training options; on_candidate is told of each flow trained.
struct FlowSearch {
  flow::FlowConfig config;
  std::vector<int> layers = paper_layer_grid();
  flow::FlowTrainingOptions options = feasibility_flow_training();
  std::function<void(const LayerCandidate&)> on_candidate;
};

// What a model records of the data set it is trained on.
struct ModelRecord {
  common::PartCatalog catalog;         // as a model keeps it (model_catalog of the data set's)
  graph::RobotConfig robot;            // the cell the data set was labelled with
  geometry::GeometryOptions geometry;  // the options its embeddings' geometry was made with
  nlohmann::json provenance;           // report["provenance"]: where data and encoder came from
};

// The model of encoder on a data set's embeddings (train: [n, d] of train_graphs, the feasible train
// designs; val: [m, d], val_feasible their labels): train_feasibility_model's layer search, then
// the domain, the record, and with background ([k, d], embeddings of near-misses of the train
// designs) the near-miss ratio as its score (use_near_miss_ratio).
FeasibilityModel fit_feasibility_model(graph::GraceModel encoder, const std::vector<graph::GraceGraph>& train_graphs, const Eigen::MatrixXd& train,
                                       const Eigen::MatrixXd& val, const std::vector<bool>& val_feasible, const FlowSearch& search,
                                       const ModelRecord& record, const Eigen::MatrixXd* background = nullptr);

// What train-flow trains: the flows' search, the score (near_misses: the near-miss ratio against
// that many near-misses of each feasible train design; absent: log q), and δ at a val false-positive
// rate instead of Youden's J (delta_at_fpr > 0).
struct ModelTraining {
  FlowSearch flows;
  std::optional<int> near_misses;
  double delta_at_fpr = 0.0;
};

// One model per encoder (each named in encoder_names; trained with other seeds, say) on the train
// (feasible) and val designs of a data set, the one whose score has the best val AUROC kept; with
// several, report["encoder_search"] lists each encoder's val AUROC. record.provenance gains the
// kept encoder's name ("encoder"). The near-misses' geometry is made once for every encoder.
// Throws common::InputError when fewer than two near-misses can be made.
FeasibilityModel train_best_feasibility_model(std::vector<graph::GraceModel> encoders, const std::vector<std::string>& encoder_names,
                                              const std::vector<samples::LoadedAssembly>& train, const std::vector<samples::LoadedAssembly>& val,
                                              const ModelTraining& training, const ModelRecord& record);

}  // namespace feasiflow::analysis
