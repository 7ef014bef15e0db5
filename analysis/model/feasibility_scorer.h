// FeasibilityScorer: what every learned feasibility score offers — a feasibility model's (log q or
// the near-miss ratio, FeasibilityModel) and an ensemble's (EnsembleModel) — so that score,
// explain, the gradient maps and the counterfactual search take any of them. load_feasibility_scorer
// reads either from its folder.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "analysis/model/feasibility_score.h"
#include "common/part_types.h"
#include "flow/flow_model.h"
#include "geometry/assembly_geometry.h"
#include "graph/encoder/grace_model.h"
#include "graph/planner/robot_config.h"

namespace feasiflow::analysis {

// Whether score() checks each design against the scorer's domain (counterfactual candidates are
// scored outside it on purpose; a design whose log q is not finite is outside it either way).
enum class DomainCheck { on, off };

struct FeasibilityModel;

class FeasibilityScorer {
 public:
  virtual ~FeasibilityScorer() = default;

  // What the score is, as a kind and for a reader: "log q", "near-miss ratio", "ensemble of 3
  // standardised scores".
  virtual ScoreKind score_kind() const = 0;
  virtual std::string score_name() const = 0;
  // Its row name and scores.csv column in an evaluation ("GRACE + NF, Gaussian base, 749 layers",
  // "nf_gaussian"; "model_near_miss_ratio"; "model_ensemble"). A feasibility model's name says its
  // embedding where that is not surface_messages.
  virtual std::string classifier_name() const = 0;
  virtual std::string classifier_column() const = 0;
  // The feasibility models the score is made of, in order: a model itself, an ensemble its members.
  // The views of a flow (log q's terms, the latent space, the likelihood ablation) are of the first.
  virtual std::vector<const FeasibilityModel*> models() const = 0;
  // δ: a design is predicted feasible when its score ≥ δ.
  virtual double threshold() const = 0;
  // The catalog, robot cell and geometry options of the data its scores were fitted on: a design's
  // geometry is derived with these options, counterfactuals are checked under this cell.
  virtual const common::PartCatalog& part_catalog() const = 0;
  virtual const graph::RobotConfig& robot_cell() const = 0;
  virtual const geometry::GeometryOptions& geometry_options() const = 0;

  // Scores graphs (ids: one per graph): the score, its terms, the verdict at δ, and with
  // DomainCheck::on the reasons a design lies outside the domain.
  virtual std::vector<FeasibilityScore> score(const std::vector<graph::GraceGraph>& graphs, const std::vector<std::string>& ids,
                                              DomainCheck check = DomainCheck::on) const = 0;
  // ∂ score / ∂ (the graph's raw input features), through every encoder the score uses.
  virtual graph::GraceFeatureGradient score_feature_gradient(const graph::GraceGraph& graph) const = 0;
  // The spread of the training designs' features (the encoder's normalisation): the unit a gradient
  // map states sensitivities in (per standard deviation of each feature).
  virtual const graph::FeatureNormalisation& feature_normalisation() const = 0;
  // Whether it records a domain (models made before domains did not): without one, designs get a
  // verdict wherever their log q is finite.
  virtual bool has_domain() const = 0;
  // Scores with the flows' coupling weights rounded to precision (score --flow-weights); throws
  // std::invalid_argument when a weight does not fit it.
  virtual void set_flow_precision(flow::WeightPrecision precision) = 0;
};

// The scorer in folder: an ensemble (ensemble.json) or a feasibility model (model.json).
std::unique_ptr<FeasibilityScorer> load_feasibility_scorer(const std::filesystem::path& folder);

}  // namespace feasiflow::analysis
