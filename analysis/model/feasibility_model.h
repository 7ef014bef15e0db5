// FeasibilityModel: the paper's classifier. The GRACE encoder embeds an assembly graph (its
// hidden width, 94 values, in the paper's surface_messages embedding; up to four times that in the
// others: graph::GraceEmbedding), the flow gives log q of the embedding, and a design is
// predicted feasible when its score ≥ δ, δ chosen on the validation set. The score is log q (the
// paper's) or, for a model trained with `train-flow --score near-miss-ratio`, a likelihood ratio
// of the embedding against near-miss designs (use_near_miss_ratio). train_feasibility_model()
// runs the layer search (analysis/model/model_training.h: the whole training on a data set).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/model/gaussian_likelihood_ratio.h"
#include "analysis/model/feasibility_score.h"
#include "analysis/model/feasibility_scorer.h"
#include "analysis/model/model_domain.h"
#include "common/part_types.h"
#include "flow/flow_model.h"
#include "geometry/assembly_geometry.h"
#include "graph/planner/robot_config.h"
#include "graph/encoder/grace_model.h"

namespace feasiflow::analysis {

struct FeasibilityModel : FeasibilityScorer {
  graph::GraceModel encoder;
  flow::FlowModel flow;
  double delta = 0.0;     // threshold on the score
  // When present, the score is this log-likelihood ratio of the embedding, feasible designs against
  // near-misses of them (nats, up to a constant); absent, it is the flow's log q.
  std::optional<GaussianLikelihoodRatio> near_miss_ratio;
  nlohmann::json report;  // how it was chosen: the layer search, δ's method and rates, provenance
  std::optional<ModelDomain> domain;  // what it was trained on (absent in models made before domains)
  // The part catalog of its data set (types, roles, colours; mesh paths as there, not read):
  // its type names are the encoder's part_types().
  common::PartCatalog catalog = common::builtin_part_catalog();
  // The robot cell its data set was labelled with (models made before cells were recorded: the
  // paper cell); explain and report check counterfactuals under it unless told otherwise.
  graph::RobotConfig robot;
  // The options its embeddings' geometry was made with (contacts, surface distances): score,
  // explain, report and evaluate derive a design's geometry with them, and refuse other values
  // given on the command line (models made before this was recorded: the defaults, as all were).
  geometry::GeometryOptions geometry;

  // Scores graphs (ids: one per graph) through embedding and flow, each checked against the domain
  // unless told not to. A design whose log q is not finite is outside the domain, with that reason
  // (never a silent score).
  std::vector<FeasibilityScore> score(const std::vector<graph::GraceGraph>& graphs, const std::vector<std::string>& ids,
                                      DomainCheck check = DomainCheck::on) const override;
  // The score's gradient through the flow (or the ratio) and the encoder to the raw features.
  graph::GraceFeatureGradient score_feature_gradient(const graph::GraceGraph& graph) const override;
  const graph::FeatureNormalisation& feature_normalisation() const override { return encoder.normalisation(); }
  double threshold() const override { return delta; }
  const common::PartCatalog& part_catalog() const override { return catalog; }
  const graph::RobotConfig& robot_cell() const override { return robot; }
  const geometry::GeometryOptions& geometry_options() const override { return geometry; }
  bool has_domain() const override { return domain.has_value(); }
  void set_flow_precision(flow::WeightPrecision precision) override { flow.set_inference_precision(precision); }
  // The same for already embedded designs ([n, d]) and the flow's scores of them, without the domain
  // check (but a log q that is not finite still makes a design outside the domain).
  std::vector<FeasibilityScore> verdicts(const Eigen::MatrixXd& embeddings, const flow::FlowScores& scores,
                                         const std::vector<std::string>& ids) const;
  // The score of each embedding ([n, d] → [n]) and its gradient with respect to them ([n, d]).
  Eigen::VectorXd feasibility_score(const Eigen::MatrixXd& embeddings) const;
  Eigen::MatrixXd feasibility_score_gradient(const Eigen::MatrixXd& embeddings) const;
  ScoreKind score_kind() const override { return near_miss_ratio ? ScoreKind::near_miss_ratio : ScoreKind::log_q; }
  // "log q" or "near-miss ratio".
  std::string score_name() const override { return near_miss_ratio ? "near-miss ratio" : "log q"; }
  std::string classifier_name() const override;
  std::string classifier_column() const override;
  std::vector<const FeasibilityModel*> models() const override { return {this}; }
  Eigen::MatrixXd embed(const std::vector<graph::GraceGraph>& graphs) const { return encoder.embed(graphs); }
  // Sets score.out_of_domain for the design of graph and embedding (nothing without a domain).
  void check_domain(FeasibilityScore& score, const graph::GraceGraph& graph, const Eigen::RowVectorXd& embedding) const;

  // Folder: model.json (δ, the score, report, domain, versions, a checksum of every weight file),
  // encoder/ (GraceModel), flow/ (FlowModel), near_miss_ratio.json when the score is that ratio. Written beside folder and moved into place, replacing an
  // earlier model there; a folder of other files is refused (common::InputError). Loading refuses
  // weight files whose checksum differs, naming the file.
  void save(const std::filesystem::path& folder) const;
  // Throws what save(folder) would for the folder (a file, or a folder of other files), naming
  // field: checked before a training, so that hours of it do not end in that error.
  static void check_folder(const std::filesystem::path& folder, const std::string& field);
  // Rewrites model.json only (δ, report, domain, the checksums of the weights as they are).
  void save_description(const std::filesystem::path& folder) const;
  static FeasibilityModel load(const std::filesystem::path& folder);
};

// A data set's catalog as a model keeps it: types, roles and colours, no folder.
common::PartCatalog model_catalog(const common::PartCatalog& dataset_catalog);

struct LayerCandidate {
  int blocks = 0;
  double val_auroc = 0.0;
  int best_epoch = 0;
  double seconds = 0.0;
  int diverged_epoch = 0;  // training stopped there, every step non-finite (0: it did not)
  std::string failure;     // why no flow of this size could be trained (empty: one was)
};

// The flow training settings a feasibility model starts from (train-flow, the Table 1 experiment):
// FlowTrainingOptions' defaults (the paper's) plus training noise of 0.1 of each coordinate's std.
// The noise keeps the density from tightening onto the training embeddings; at the paper's size it
// raised the 6-part test AUROC (docs/decisions/flow-training-noise.md).
flow::FlowTrainingOptions feasibility_flow_training();

// The coupling-block counts the paper searches (its Table 1's Gaussian-base flows): 109, 200, 400, 749.
const std::vector<int>& paper_layer_grid();

// "<blocks> layers: val AUROC <auroc> (best epoch <e>, <seconds> s)", with the divergence or
// failure if any.
std::string to_string(const LayerCandidate& candidate);

// Trains one flow per entry of layers (coupling blocks) on the training embeddings with early
// stopping on validation AUROC, keeps the best, and sets δ by Youden's J on the validation set
// (the report also holds the TPR at 5 % FPR). on_candidate is called after each flow. A layer count
// whose training fails (diverged before any finite validation epoch) is reported and skipped;
// std::runtime_error when every one fails.
FeasibilityModel train_feasibility_model(graph::GraceModel encoder, const Eigen::MatrixXd& train, const Eigen::MatrixXd& val,
                                         const std::vector<bool>& val_feasible, flow::FlowConfig config,
                                         const std::vector<int>& layers, flow::FlowTrainingOptions options,
                                         const std::function<void(const LayerCandidate&)>& on_candidate = {});

// Makes the model's score the likelihood ratio of an embedding, feasible designs (train: [n, d], the
// feasible training embeddings) against background ([m, d], the embeddings of near-misses of them,
// samples::perturbed_designs; no planner label), its shrinkage chosen on val by AUROC, and sets δ by
// Youden's J on val's ratios (report["score"] says how it was fitted). val_feasible: val's labels.
void use_near_miss_ratio(FeasibilityModel& model, const Eigen::MatrixXd& train, const Eigen::MatrixXd& background,
                         const Eigen::MatrixXd& val, const std::vector<bool>& val_feasible);

// Replaces δ (Youden's J by default) with the threshold of the highest validation TPR whose
// validation FPR is at most false_positive_rate (0 < rate < 1), recorded in report["delta"]
// ("method": "val_fpr"). val: the validation embeddings, val_feasible their labels.
void set_delta_at_false_positive_rate(FeasibilityModel& model, const Eigen::MatrixXd& val, const std::vector<bool>& val_feasible,
                                      double false_positive_rate);

}  // namespace feasiflow::analysis
