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

#include "analysis/baselines/score_ensemble.h"
#include "analysis/model/feasibility_model.h"

namespace feasiflow::analysis {

struct EnsembleScore {
  FeasibilityScore combined;          // score: the mean of standardised scores; log_q, base, log_det: the first member's
  std::vector<double> member_scores;  // each member's own score, in member order
};

struct EnsembleModel {
  std::vector<FeasibilityModel> members;
  ScoreEnsemble standardisation;
  double delta = 0.0;
  nlohmann::json report;  // the members' folders and val AUROCs, the ensemble's val AUROC, δ's rates

  // Fits the standardisation and δ on the validation designs (val: their graphs, ids and labels; both
  // classes needed). members: at least two, each named in member_names (for errors and the report).
  // A member whose val scores have no spread is refused (common::InputError naming it).
  static EnsembleModel fit(std::vector<FeasibilityModel> members, const std::vector<std::string>& member_names,
                           const std::vector<graph::GraceGraph>& val, const std::vector<std::string>& val_ids, const std::vector<bool>& val_feasible);

  // Scores graphs (ids: one per graph): every member's score, their standardised mean against δ.
  std::vector<EnsembleScore> score(const std::vector<graph::GraceGraph>& graphs, const std::vector<std::string>& ids) const;
  // "ensemble of <m> standardised scores"
  std::string score_name() const;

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
