// The paper's experiment (Table 1) on a data set: embed the splits with the GRACE encoder, score
// the test split with every classifier (the NF models, OC-SVM on the same embeddings, GRACE
// sequencing trained on feasible assemblies only), and the whole pipeline from nothing.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "analysis/baselines/one_class_svm.h"
#include "analysis/experiment/design_measurements.h"
#include "analysis/metrics/evaluation.h"
#include "analysis/model/feasibility_model.h"
#include "analysis/model/near_miss_background.h"
#include "graph/encoder/grace_model.h"
#include "samples/dataset/dataset_generation.h"
#include "samples/dataset/dataset_reading.h"

namespace feasiflow::analysis {

// A data set's splits as the experiment needs them: graphs, labels, ids.
struct DatasetSplits {
  std::vector<samples::LoadedAssembly> train, val, test;  // train: feasible only
  graph::RobotConfig robot;                               // the data set's (its blocking counts)
  common::PartCatalog catalog;                            // the data set's (samples::dataset_catalog)
  geometry::GeometryOptions geometry;                     // how their geometry was derived (the near-misses' too)
};

// Reads the train (feasible), val and test splits and the data set's robot; progress(stage, done,
// total).
DatasetSplits load_splits(const std::filesystem::path& data,
                          const std::function<void(const std::string&, std::size_t, std::size_t)>& progress = {});

// Scores the test split with each model (each through its own encoder), OC-SVM and the other
// one-class baselines on the first model's embeddings (ν, γ, k, λ chosen on val; with
// background_variants > 0 also the likelihood ratio against that many near-misses of each feasible
// train design), GRACE sequencing with the first model's encoder
// (score: the smallest step probability of its most probable complete sequence, threshold the
// encoder's confidence threshold), and the simple-statistic baselines: the best single design
// statistic (chosen on val) and logistic regression and boosted trees on all of them (trained on
// the val labels; rows left out when val lacks a class).
Evaluation evaluate_classifiers(const std::vector<const FeasibilityModel*>& models, const DatasetSplits& splits,
                                const OneClassSvmGrid& svm_grid = {}, int background_variants = kNearMissVariants);
// The evaluation of any scorer: its models' rows and the baselines as evaluate_classifiers gives
// them; a scorer made of several models (an ensemble) gets its own row after theirs, its scores
// its own (no domain check, as the models' rows), its threshold its own.
Evaluation evaluate_scorer(const FeasibilityScorer& scorer, const DatasetSplits& splits);
// The same from the splits' measurements (train: the embeddings and, for the likelihood ratio, its
// near-misses' embeddings; val and test: in full); the models' rows come first, in their order
// (add_model_ensemble relies on it). The measurements
// may have been measured in blocks by several processes and joined.
Evaluation evaluate_measurements(const std::vector<const FeasibilityModel*>& models, const DesignMeasurements& train,
                                 const DesignMeasurements& val, const DesignMeasurements& test, const common::PartCatalog& catalog,
                                 const OneClassSvmGrid& svm_grid = {});

// Inserts, after the classifiers first_row … first_row + model_rows − 1 of e (feasibility models'
// rows, which evaluate_measurements puts first), their ensemble: the mean of their scores, each
// standardised on the val designs (ScoreEnsemble; no label used), column "model_ensemble", δ by
// Youden's J on val (e.val_labels must hold both classes, as evaluate_measurements ensures).
// model_rows ≥ 2 rows within e, each with its val scores (std::invalid_argument otherwise); a
// member whose val scores have no spread is refused (common::InputError naming it).
void add_model_ensemble(Evaluation& e, std::size_t first_row, std::size_t model_rows);

struct Table1Options {
  samples::DatasetOptions dataset;  // default: the paper's sizes, 6036 five-part + 2865 six-part
  graph::GraceTrainingOptions grace;
  flow::FlowConfig flow;
  flow::FlowTrainingOptions flow_training;
  std::vector<int> gaussian_layers = paper_layer_grid();
  std::vector<int> resampled_layers{109};
  // Beyond the paper: models scored by the near-miss ratio (train-flow --score near-miss-ratio),
  // one on each of ratio_embeddings for each of grace_trainings GRACE trainings (seeds grace.seed,
  // grace.seed + 1, …; the paper's flows are on the first), each with a flow (for log q and the
  // domain) of ratio_layers blocks trained with ratio_flow_training; with two or more such
  // models, their ensemble (add_model_ensemble, and as a model in ensemble/ that score and explain
  // take; left out, with a log line, when a member scores every val design alike). Empty ratio_layers or ratio_embeddings: none. The default pair of
  // embeddings made the best ensemble on val at the paper's size (docs/results/table1.md).
  int grace_trainings = 1;
  std::vector<int> ratio_layers{109};
  std::vector<graph::GraceEmbedding> ratio_embeddings{graph::GraceEmbedding::surface_messages_spread,
                                                      graph::GraceEmbedding::surface_messages_extremes};
  flow::FlowTrainingOptions ratio_flow_training;
  OneClassSvmGrid svm_grid;
  std::string preset = "paper";
  Table1Options();
  // Finishes in minutes on two cores: 300 + 150 designs, short training, small flows.
  static Table1Options small();
};

// Into out: data/ (the generated data set with its difficulty.json; complete designs are reused
// on a rerun), grace/ (the encoder; grace_seed<s>/ for each further training), nf_gaussian/ and
// nf_resampled/ (feasibility models), near_miss_ratio/ and near_miss_ratio_<embedding>/ (and
// their _seed<s>/ on each further training), and table1.md, results.json, scores.csv. log(message)
// reports each stage.
Evaluation run_table1_experiment(const Table1Options& options, const std::filesystem::path& out,
                                 const std::function<void(const std::string&)>& log);

}  // namespace feasiflow::analysis
