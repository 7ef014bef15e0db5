// EnsembleModel: several feasibility models scored as one — the ensemble row of `evaluate
// --ensemble` as a model `score` can use. Each member's score is standardised by its mean and
// standard deviation over the validation designs (ScoreEnsemble; no label), the standardised scores
// are averaged, and a design is predicted feasible when that mean ≥ δ (Youden's J on the val
// designs' means). A design outside any member's domain is outside the ensemble's.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/model/score_ensemble.h"
#include "analysis/model/feasibility_model.h"

namespace feasiflow::analysis {

struct EnsembleModel : FeasibilityScorer {
  std::vector<FeasibilityModel> members;
  ScoreEnsemble standardisation;
  double delta = 0.0;
  nlohmann::json report;  // the members' folders and val AUROCs, the ensemble's val AUROC, δ's rates

  // Fits the standardisation and δ on the validation designs (val: their graphs, ids and labels; both
  // classes needed). members: at least two, each named in member_names (for errors and the report).
  // A member whose val scores have no spread is refused (common::InputError naming it).
  static EnsembleModel fit(std::vector<FeasibilityModel> members, const std::vector<std::string>& member_names,
                           const std::vector<graph::GraceGraph>& val, const std::vector<std::string>& val_ids, const std::vector<bool>& val_feasible);

  // Scores graphs (ids: one per graph): score is the members' standardised mean against δ,
  // member_scores their own; log_q, base and log_det are the first member's. A design outside any
  // member's domain is outside the ensemble's.
  std::vector<FeasibilityScore> score(const std::vector<graph::GraceGraph>& graphs, const std::vector<std::string>& ids,
                                      DomainCheck check = DomainCheck::on) const override;
  // The members' feature gradients, each divided by the member's val standard deviation and their
  // count: the gradient of the standardised mean.
  graph::GraceFeatureGradient score_feature_gradient(const graph::GraceGraph& graph) const override;
  ScoreKind score_kind() const override { return ScoreKind::ensemble; }
  // "ensemble of <m> standardised scores"
  std::string score_name() const override;
  // "Ensemble of <m> feasibility models (…)", "model_ensemble" (as evaluate --ensemble's row).
  std::string classifier_name() const override;
  std::string classifier_column() const override { return "model_ensemble"; }
  std::vector<const FeasibilityModel*> models() const override;
  double threshold() const override { return delta; }
  // The first member's (fit checks that the members share geometry options; they come from one data set).
  const common::PartCatalog& part_catalog() const override { return members.front().catalog; }
  const graph::RobotConfig& robot_cell() const override { return members.front().robot; }
  const geometry::GeometryOptions& geometry_options() const override { return members.front().geometry; }
  const graph::FeatureNormalisation& feature_normalisation() const override { return members.front().feature_normalisation(); }
  bool has_domain() const override;
  void set_flow_precision(flow::WeightPrecision precision) override;

  // Folder: ensemble.json (δ, the val statistics, report) and member_<k>/ (each a FeasibilityModel
  // folder, with its checksums), written whole or not at all; an earlier ensemble there is replaced,
  // a folder of other files refused (common::InputError).
  void save(const std::filesystem::path& folder) const;
  // Throws what save(folder) would for the folder, naming field (checked before the fit).
  static void check_folder(const std::filesystem::path& folder, const std::string& field);
  static EnsembleModel load(const std::filesystem::path& folder);
  // Whether folder holds an ensemble (ensemble.json), not a single model.
  static bool is_ensemble(const std::filesystem::path& folder);
};

}  // namespace feasiflow::analysis
