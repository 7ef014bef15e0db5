#include "analysis/model/ensemble_model.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "analysis/metrics/roc.h"
#include "analysis/metrics/threshold.h"
#include "common/atomic_file.h"
#include "common/input_error.h"
#include "common/json_file.h"
#include "common/staged_folder.h"
#include "geometry/geometry_options_json.h"

namespace feasiflow::analysis {

namespace {

constexpr const char* kFile = "ensemble.json";
constexpr const char* kKind = "feasibility ensemble";
constexpr const char* kFormat = "feasiflow-ensemble-model";
constexpr int kFormatVersion = 1;

std::string member_folder(std::size_t k) { return fmt::format("member_{}", k); }

std::vector<double> as_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// The members' scores of graphs ([n, m]) and each member's FeasibilityScore.
Eigen::MatrixXd member_scores(const std::vector<FeasibilityModel>& members, const std::vector<graph::GraceGraph>& graphs,
                              const std::vector<std::string>& ids, DomainCheck check = DomainCheck::on,
                              std::vector<std::vector<FeasibilityScore>>* each = nullptr) {
  Eigen::MatrixXd scores(static_cast<Eigen::Index>(graphs.size()), static_cast<Eigen::Index>(members.size()));
  for (std::size_t k = 0; k < members.size(); ++k) {
    std::vector<FeasibilityScore> s = members[k].score(graphs, ids, check);
    for (std::size_t i = 0; i < s.size(); ++i) scores(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = s[i].score;
    if (each != nullptr) each->push_back(std::move(s));
  }
  return scores;
}

}  // namespace

EnsembleModel EnsembleModel::fit(std::vector<FeasibilityModel> members, const std::vector<std::string>& member_names,
                                 const std::vector<graph::GraceGraph>& val, const std::vector<std::string>& val_ids,
                                 const std::vector<bool>& val_feasible) {
  if (members.size() < 2 || member_names.size() != members.size()) throw std::invalid_argument("EnsembleModel::fit: at least two named members");
  if (val.size() != val_feasible.size() || val.size() != val_ids.size()) throw std::invalid_argument("EnsembleModel::fit: one id and label per val graph");
  // One design's geometry serves every member: they must have been made with the same.
  for (std::size_t k = 1; k < members.size(); ++k) {
    if (!geometry::same_geometry_options(members[k].geometry, members[0].geometry)) {
      throw common::InputError(member_names[k], "geometry", "its geometry options differ from " + member_names[0] + "'s");
    }
  }
  EnsembleModel e;
  e.members = std::move(members);
  const Eigen::MatrixXd scores = member_scores(e.members, val, val_ids);
  e.standardisation = ScoreEnsemble::fit(scores, member_names);
  const std::vector<double> combined = as_vector(e.standardisation.score(scores));
  const ThresholdChoice delta = youden_threshold(combined, val_feasible);
  e.delta = delta.threshold;
  nlohmann::json members_report = nlohmann::json::array();
  for (std::size_t k = 0; k < e.members.size(); ++k) {
    members_report.push_back({{"model", member_names[k]}, {"score", e.members[k].score_name()},
                              {"val_auroc", auroc(as_vector(scores.col(static_cast<Eigen::Index>(k))), val_feasible)}});
  }
  e.report = {{"members", members_report},
              {"val_auroc", auroc(combined, val_feasible)},
              {"delta", {{"method", "youden"}, {"val_tpr", delta.true_positive_rate}, {"val_fpr", delta.false_positive_rate}}}};
  return e;
}

std::vector<FeasibilityScore> EnsembleModel::score(const std::vector<graph::GraceGraph>& graphs, const std::vector<std::string>& ids,
                                                   DomainCheck check) const {
  std::vector<std::vector<FeasibilityScore>> each;
  const Eigen::MatrixXd scores = member_scores(members, graphs, ids, check, &each);
  const Eigen::VectorXd combined = standardisation.score(scores);
  std::vector<FeasibilityScore> out(graphs.size());
  for (std::size_t i = 0; i < graphs.size(); ++i) {
    FeasibilityScore& s = out[i];
    s = each.front()[i];
    s.score = combined(static_cast<Eigen::Index>(i));
    s.out_of_domain.clear();
    for (std::size_t k = 0; k < members.size(); ++k) {
      s.member_scores.push_back(each[k][i].score);
      for (const std::string& reason : each[k][i].out_of_domain) s.out_of_domain.push_back(fmt::format("member {}: {}", k, reason));
    }
    s.feasible = s.score >= delta;
  }
  return out;
}

graph::GraceFeatureGradient EnsembleModel::score_feature_gradient(const graph::GraceGraph& graph) const {
  const Eigen::RowVectorXd std_dev = standardisation.std_dev();
  graph::GraceFeatureGradient sum;
  for (std::size_t k = 0; k < members.size(); ++k) {
    const double weight = 1.0 / (std_dev(static_cast<Eigen::Index>(k)) * static_cast<double>(members.size()));
    const graph::GraceFeatureGradient g = members[k].score_feature_gradient(graph);
    if (k == 0) {
      sum = {weight * g.surface, weight * g.part, weight * g.edge};
    } else {
      sum.surface += weight * g.surface;
      sum.part += weight * g.part;
      sum.edge += weight * g.edge;
    }
  }
  return sum;
}

bool EnsembleModel::has_domain() const {
  return std::all_of(members.begin(), members.end(), [](const FeasibilityModel& m) { return m.has_domain(); });
}

void EnsembleModel::set_flow_precision(flow::WeightPrecision precision) {
  for (FeasibilityModel& m : members) m.set_flow_precision(precision);
}

std::string EnsembleModel::score_name() const { return fmt::format("ensemble of {} standardised scores", members.size()); }

std::string EnsembleModel::classifier_name() const {
  return fmt::format("Ensemble of {} feasibility models (their scores standardised on val, averaged)", members.size());
}

std::vector<const FeasibilityModel*> EnsembleModel::models() const {
  std::vector<const FeasibilityModel*> out;
  for (const FeasibilityModel& m : members) out.push_back(&m);
  return out;
}

void EnsembleModel::check_folder(const std::filesystem::path& folder, const std::string& field) {
  common::checked_folder_target(folder, kFile, field, kKind);
}

void EnsembleModel::save(const std::filesystem::path& folder) const {
  common::StagedFolder staged(folder, kFile, "", kKind);
  nlohmann::json names = nlohmann::json::array();
  for (std::size_t k = 0; k < members.size(); ++k) {
    members[k].save(staged.path() / member_folder(k));
    names.push_back(member_folder(k));
  }
  const Eigen::RowVectorXd mean = standardisation.mean(), std_dev = standardisation.std_dev();
  const nlohmann::json doc = {{"format", kFormat},
                              {"format_version", kFormatVersion},
                              {"members", names},
                              {"val_mean", std::vector<double>(mean.data(), mean.data() + mean.size())},
                              {"val_std", std::vector<double>(std_dev.data(), std_dev.data() + std_dev.size())},
                              {"delta", delta},
                              {"report", report}};
  common::write_file_atomically(staged.path() / kFile, doc.dump(2) + "\n");
  staged.commit();
}

EnsembleModel EnsembleModel::load(const std::filesystem::path& folder) {
  const std::string file = (folder / kFile).string();
  const nlohmann::json doc = common::read_versioned_json_file(file, "a feasibility ensemble (from feasiflow ensemble)", kFormat, kFormatVersion);
  const auto numbers = [&](const char* key) {
    if (!doc.contains(key) || !doc[key].is_array()) throw common::InputError(file, key, "missing or not a list");
    std::vector<double> v;
    for (const auto& x : doc[key]) {
      if (!x.is_number()) throw common::InputError(file, key, "must hold numbers");
      v.push_back(x.get<double>());
    }
    return Eigen::RowVectorXd(Eigen::Map<const Eigen::RowVectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
  };
  if (!doc.contains("members") || !doc["members"].is_array() || doc["members"].size() < 2) {
    throw common::InputError(file, "members", "must list at least two member folders");
  }
  if (!doc.contains("delta") || !doc["delta"].is_number()) throw common::InputError(file, "delta", "missing or not a number");
  EnsembleModel e;
  for (const auto& name : doc["members"]) {
    if (!name.is_string() || name.get<std::string>().find('/') != std::string::npos || name.get<std::string>().rfind("member_", 0) != 0) {
      throw common::InputError(file, "members", "must name member_<k> folders beside it");
    }
    e.members.push_back(FeasibilityModel::load(folder / name.get<std::string>()));
  }
  const Eigen::RowVectorXd mean = numbers("val_mean"), std_dev = numbers("val_std");
  if (mean.size() != static_cast<Eigen::Index>(e.members.size()) || std_dev.size() != mean.size()) {
    throw common::InputError(file, "val_mean", "needs one mean and one deviation per member");
  }
  try {
    e.standardisation = ScoreEnsemble::from_statistics(mean, std_dev);
  } catch (const std::invalid_argument&) {
    throw common::InputError(file, "val_std", "every member's mean must be finite and its deviation positive");
  }
  e.delta = doc["delta"].get<double>();
  e.report = doc.value("report", nlohmann::json::object());
  return e;
}

bool EnsembleModel::is_ensemble(const std::filesystem::path& folder) { return std::filesystem::exists(folder / kFile); }

}  // namespace feasiflow::analysis
