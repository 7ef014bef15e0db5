#include "analysis/model/feasibility_model.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>
#include <system_error>

#include "analysis/metrics/roc.h"
#include "analysis/metrics/threshold.h"
#include "common/atomic_file.h"
#include "common/file_checksum.h"
#include "common/input_error.h"
#include "common/json_file.h"
#include "common/readable_number.h"
#include "common/stage_log.h"
#include "common/staged_folder.h"
#include "geometry/assembly.h"
#include "geometry/geometry_options_json.h"

namespace feasiflow::analysis {

namespace {

constexpr const char* kFormat = "feasiflow-model";
constexpr const char* kNearMissRatioFile = "near_miss_ratio.json";
constexpr const char* kModelFile = "model.json";
constexpr const char* kModelKind = "feasibility model";
constexpr int kFormatVersion = 1;

std::vector<double> as_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

constexpr const char* kNoDensityReason = "log q is not finite: the flow gives the design no density";

}  // namespace

std::vector<FeasibilityScore> FeasibilityModel::score(const std::vector<graph::GraceGraph>& graphs,
                                                      const std::vector<std::string>& ids, DomainCheck check) const {
  if (graphs.empty()) return {};
  common::StageLog stage("scored " + std::to_string(graphs.size()) + " designs: GRACE embedding and " + score_name(),
                         common::StageLog::kPerDesignMinimumMs);
  const Eigen::MatrixXd embeddings = encoder.embed(graphs);
  std::vector<FeasibilityScore> out = verdicts(embeddings, flow.score(embeddings), ids);
  if (check == DomainCheck::on) {
    for (std::size_t i = 0; i < out.size(); ++i) check_domain(out[i], graphs[i], embeddings.row(static_cast<Eigen::Index>(i)));
  }
  return out;
}

graph::GraceFeatureGradient FeasibilityModel::score_feature_gradient(const graph::GraceGraph& graph) const {
  const Eigen::MatrixXd embedding = encoder.embed({graph});
  return encoder.embedding_gradient(graph, feasibility_score_gradient(embedding).row(0).transpose());
}

void FeasibilityModel::check_domain(FeasibilityScore& score, const graph::GraceGraph& graph, const Eigen::RowVectorXd& embedding) const {
  if (domain) {
    for (std::string& reason : out_of_domain_reasons(*domain, graph, embedding, score.log_q)) {
      if (std::find(score.out_of_domain.begin(), score.out_of_domain.end(), reason) == score.out_of_domain.end()) {
        score.out_of_domain.push_back(std::move(reason));
      }
    }
    return;
  }
  // A model without a domain still knows its catalog: a type outside it has no input column.
  const std::vector<std::string>& known = encoder.part_types();
  std::set<std::string> reported;
  for (std::size_t p = 0; p < graph.part_types.size(); ++p) {
    const std::string& t = graph.part_types[p];
    if (t.empty() || std::find(known.begin(), known.end(), t) != known.end() || !reported.insert(t).second) continue;
    score.out_of_domain.push_back(fmt::format("part '{}' is of type {}, not in the model's catalog ({})", graph.part_ids[p], t, fmt::join(known, ", ")));
  }
}

std::vector<FeasibilityScore> FeasibilityModel::verdicts(const Eigen::MatrixXd& embeddings, const flow::FlowScores& s,
                                                         const std::vector<std::string>& ids) const {
  if (ids.size() != static_cast<std::size_t>(s.log_q.size()) || embeddings.rows() != s.log_q.size()) {
    throw std::invalid_argument("verdicts: one id and one embedding per scored design");
  }
  const Eigen::VectorXd scores = near_miss_ratio ? near_miss_ratio->score(embeddings) : s.log_q;
  std::vector<FeasibilityScore> out(static_cast<std::size_t>(s.log_q.size()));
  for (std::size_t i = 0; i < out.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    out[i] = {scores(r), s.log_q(r), s.base(r), s.log_det(r), scores(r) >= delta, {}, {}};
    // A design so far from the training designs that the flow gives it no density has no verdict.
    if (!std::isfinite(s.log_q(r))) out[i].out_of_domain.push_back(kNoDensityReason);
  }
  return out;
}

Eigen::VectorXd FeasibilityModel::feasibility_score(const Eigen::MatrixXd& embeddings) const {
  return near_miss_ratio ? near_miss_ratio->score(embeddings) : flow.score(embeddings).log_q;
}

Eigen::MatrixXd FeasibilityModel::feasibility_score_gradient(const Eigen::MatrixXd& embeddings) const {
  return near_miss_ratio ? near_miss_ratio->gradient(embeddings) : flow.log_q_gradient(embeddings);
}

namespace {

// The checksum of every file of the encoder, the flow and the near-miss ratio, by path relative to
// the model folder.
nlohmann::json weight_checksums(const std::filesystem::path& folder) {
  std::map<std::string, std::string> sums;
  if (std::filesystem::is_regular_file(folder / kNearMissRatioFile)) sums[kNearMissRatioFile] = common::file_checksum(folder / kNearMissRatioFile);
  for (const char* part : {"encoder", "flow"}) {
    if (!std::filesystem::is_directory(folder / part)) continue;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(folder / part)) {
      if (entry.is_regular_file()) sums[std::filesystem::relative(entry.path(), folder).generic_string()] = common::file_checksum(entry.path());
    }
  }
  return sums;
}

}  // namespace

void FeasibilityModel::check_folder(const std::filesystem::path& folder, const std::string& field) {
  common::checked_folder_target(folder, kModelFile, field, kModelKind);
}

void FeasibilityModel::save(const std::filesystem::path& folder) const {
  // Written whole: a save killed mid-way leaves the previous model (or none), never a new flow
  // beside an old δ.
  common::StagedFolder staged(folder, kModelFile, "", kModelKind);
  encoder.save(staged.path() / "encoder");
  flow.save(staged.path() / "flow");
  if (near_miss_ratio) common::write_file_atomically(staged.path() / kNearMissRatioFile, near_miss_ratio->to_json().dump() + "\n");
  save_description(staged.path());
  staged.commit();
}

void FeasibilityModel::save_description(const std::filesystem::path& folder) const {
  nlohmann::json doc = {{"format", kFormat}, {"format_version", kFormatVersion}, {"delta", delta},
                        {"score", to_string(score_kind())},
                        {"encoder", "encoder"}, {"flow", "flow"}, {"report", report}, {"files", weight_checksums(folder)},
                        {"catalog", common::part_catalog_to_json(catalog)}, {"robot", graph::robot_config_to_json(robot)},
                        {"geometry", geometry::geometry_options_to_json(geometry)}};
  if (domain) doc["domain"] = to_json(*domain);
  common::write_file_atomically(folder / "model.json", doc.dump(2) + "\n");
}

FeasibilityModel FeasibilityModel::load(const std::filesystem::path& folder) {
  common::StageLog stage("model " + folder.string() + " loaded");
  const std::string file = (folder / "model.json").string();
  if (std::filesystem::exists(folder / "ensemble.json")) {
    throw common::InputError((folder / "ensemble.json").string(), "",
                             "an ensemble of feasibility models: `score` takes it; this command takes one model (one of its member_<k>/ folders)");
  }
  const nlohmann::json doc = common::read_versioned_json_file(file, "a feasibility model (from train-flow)", kFormat, kFormatVersion);
  if (!doc.contains("delta") || !doc["delta"].is_number()) throw common::InputError(file, "delta", "missing or not a number");
  FeasibilityModel model;
  model.delta = doc["delta"].get<double>();
  model.report = doc.value("report", nlohmann::json::object());
  if (doc.contains("domain")) model.domain = model_domain_from_json(doc["domain"], file);
  // Weights whose bytes changed since the save (a flipped byte, a hand-edited flow config) would
  // load as a different model: refused, naming the file.
  if (doc.contains("files")) {
    if (!doc["files"].is_object()) throw common::InputError(file, "files", "must map file names to checksums");
    for (const auto& [name, sum] : doc["files"].items()) {
      const std::filesystem::path weights = folder / name;
      if (!sum.is_string()) throw common::InputError(file, "files." + name, "must be a checksum");
      std::error_code error;  // a name the file system refuses (too long, say) is missing too
      if (!std::filesystem::is_regular_file(weights, error)) throw common::InputError(weights.string(), "", "missing: model.json lists it");
      if (common::file_checksum(weights) != sum.get<std::string>()) {
        throw common::InputError(weights.string(), "", "its bytes differ from the checksum in model.json: changed or damaged since the model was saved");
      }
    }
  }
  // The weight folders, "encoder" and "flow" unless model.json names others.
  const auto weights_folder = [&](const std::string& key) {
    if (!doc.contains(key)) return folder / key;
    if (!doc[key].is_string()) throw common::InputError(file, key, "must be a folder name");
    return folder / doc[key].get<std::string>();
  };
  model.encoder = graph::GraceModel::load(weights_folder("encoder"));
  model.flow = flow::FlowModel::load(weights_folder("flow"));
  if (model.flow.config().dim != model.encoder.embedding_dim()) {
    throw common::InputError((folder / "flow" / "flow.json").string(), "config.dim", "differs from the encoder's embedding size");
  }
  if (model.domain && model.domain->embedding_mean.size() != model.flow.config().dim) {
    throw common::InputError(file, "domain.embedding.mean", "differs from the flow's dimension");
  }
  // Models made before the score could be chosen score by log q.
  const std::string score = doc.contains("score") && doc["score"].is_string() ? doc["score"].get<std::string>() : "log_q";
  if (doc.contains("score") && !doc["score"].is_string()) throw common::InputError(file, "score", "must be \"log_q\" or \"near_miss_ratio\"");
  if (score == "near_miss_ratio") {
    const std::string ratio_file = (folder / kNearMissRatioFile).string();
    if (!doc.contains("files") || !doc["files"].contains(kNearMissRatioFile)) throw common::InputError(file, "files", std::string("must list ") + kNearMissRatioFile);
    model.near_miss_ratio = GaussianLikelihoodRatio::from_json(common::read_json_file(ratio_file, "the near-miss ratio of a feasibility model"), ratio_file);
    if (model.near_miss_ratio->dimension() != model.encoder.embedding_dim()) {
      throw common::InputError(ratio_file, "feasible.mean", "differs from the encoder's embedding size");
    }
  } else if (score != "log_q") {
    throw common::InputError(file, "score", "must be \"log_q\" or \"near_miss_ratio\", not \"" + score + "\"");
  }
  // Models made before catalog files were all of the built-in catalog.
  model.catalog = doc.contains("catalog") ? common::part_catalog_from_json(doc["catalog"], file + ": catalog", {}) : common::builtin_part_catalog();
  if (doc.contains("robot")) model.robot = graph::parse_robot_config(doc["robot"], file + ": robot");
  if (doc.contains("geometry")) model.geometry = geometry::geometry_options_from_json(doc["geometry"], file);
  if (model.catalog.type_names() != model.encoder.part_types()) {
    throw common::InputError(file, "catalog.types", "differ from the part types the encoder was trained with");
  }
  return model;
}

common::PartCatalog model_catalog(const common::PartCatalog& dataset_catalog) {
  common::PartCatalog c = dataset_catalog;
  c.folder.clear();
  return c;
}

flow::FlowTrainingOptions feasibility_flow_training() {
  flow::FlowTrainingOptions options;
  options.input_noise = 0.1;
  return options;
}

std::string to_string(const LayerCandidate& c) {
  if (!c.failure.empty()) return fmt::format("{} layers: not trained ({}; {:.0f} s)", c.blocks, c.failure, c.seconds);
  return fmt::format("{} layers: val AUROC {:.4f} (best epoch {}, {:.0f} s{})", c.blocks, c.val_auroc, c.best_epoch, c.seconds,
                     c.diverged_epoch ? fmt::format("; training diverged in epoch {} and stopped", c.diverged_epoch) : "");
}

FeasibilityModel train_feasibility_model(graph::GraceModel encoder, const Eigen::MatrixXd& train, const Eigen::MatrixXd& val,
                                         const std::vector<bool>& val_feasible, flow::FlowConfig config,
                                         const std::vector<int>& layers, flow::FlowTrainingOptions options,
                                         const std::function<void(const LayerCandidate&)>& on_candidate) {
  if (layers.empty()) throw std::invalid_argument("no layer counts to try");
  if (static_cast<std::size_t>(val.rows()) != val_feasible.size()) throw std::invalid_argument("validation labels differ in count");
  options.validation_score = [&](const Eigen::VectorXd& log_q) { return auroc(as_vector(log_q), val_feasible); };
  config.dim = encoder.embedding_dim();
  FeasibilityModel best;
  double best_auroc = -1.0;
  nlohmann::json search = nlohmann::json::array();
  for (int blocks : layers) {
    config.blocks = blocks;
    const auto start = std::chrono::steady_clock::now();
    LayerCandidate c;
    c.blocks = blocks;
    flow::FlowModel candidate;
    try {
      candidate = flow::FlowModel::train(train, val, config, options);
      c.val_auroc = candidate.training()["val_score"].get<double>();
      c.best_epoch = candidate.training()["best_epoch"].get<int>();
      c.diverged_epoch = candidate.training().value("diverged_in_epoch", nlohmann::json()).is_number()
                             ? candidate.training()["diverged_in_epoch"].get<int>()
                             : 0;
    } catch (const std::runtime_error& e) {
      c.failure = e.what();
    }
    c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    search.push_back(c.failure.empty() ? nlohmann::json{{"blocks", c.blocks}, {"val_auroc", c.val_auroc}, {"best_epoch", c.best_epoch},
                                                        {"diverged_in_epoch", c.diverged_epoch ? nlohmann::json(c.diverged_epoch) : nlohmann::json()},
                                                        {"seconds", c.seconds}}
                                       : nlohmann::json{{"blocks", c.blocks}, {"failure", c.failure}, {"seconds", c.seconds}});
    if (on_candidate) on_candidate(c);
    if (c.failure.empty() && c.val_auroc > best_auroc) {
      best_auroc = c.val_auroc;
      best.flow = std::move(candidate);
    }
  }
  if (best_auroc < 0.0) throw std::runtime_error("no flow could be trained at any layer count: " + search.dump());
  const std::vector<double> val_log_q = as_vector(best.flow.score(val).log_q);
  const ThresholdChoice youden = youden_threshold(val_log_q, val_feasible);
  const ThresholdChoice at_5 = threshold_at_false_positive_rate(val_log_q, val_feasible, 0.05);
  best.delta = youden.threshold;
  best.encoder = std::move(encoder);
  best.report = {{"layer_search", search},
                 {"blocks", best.flow.config().blocks},
                 {"base", flow::to_string(best.flow.config().base)},
                 {"val_auroc", best_auroc},
                 {"delta", {{"method", "youden"}, {"value", youden.threshold}, {"val_tpr", youden.true_positive_rate},
                            {"val_fpr", youden.false_positive_rate}}},
                 {"at_5_percent_fpr", {{"threshold", at_5.threshold}, {"val_tpr", at_5.true_positive_rate},
                                       {"val_fpr", at_5.false_positive_rate}}}};
  return best;
}

void set_delta_at_false_positive_rate(FeasibilityModel& model, const Eigen::MatrixXd& val, const std::vector<bool>& val_feasible,
                                      double false_positive_rate) {
  if (!(false_positive_rate > 0.0 && false_positive_rate < 1.0)) throw std::invalid_argument("the target FPR must lie in (0, 1)");
  const ThresholdChoice t = threshold_at_false_positive_rate(as_vector(model.feasibility_score(val)), val_feasible, false_positive_rate);
  model.delta = t.threshold;
  model.report["delta"] = {{"method", "val_fpr"}, {"target_fpr", false_positive_rate}, {"value", t.threshold},
                           {"val_tpr", t.true_positive_rate}, {"val_fpr", t.false_positive_rate}};
}

void use_near_miss_ratio(FeasibilityModel& model, const Eigen::MatrixXd& train, const Eigen::MatrixXd& background,
                         const Eigen::MatrixXd& val, const std::vector<bool>& val_feasible) {
  if (background.rows() < 2) throw std::invalid_argument("the near-miss ratio needs at least two near-miss designs");
  model.near_miss_ratio = GaussianLikelihoodRatio::fit_on_val(train, background, val, val_feasible);
  const std::vector<double> val_scores = as_vector(model.near_miss_ratio->score(val));
  const ThresholdChoice youden = youden_threshold(val_scores, val_feasible);
  const ThresholdChoice at_5 = threshold_at_false_positive_rate(val_scores, val_feasible, 0.05);
  model.delta = youden.threshold;
  model.report["score"] = {{"kind", "near_miss_ratio"}, {"shrinkage", model.near_miss_ratio->shrinkage()},
                           {"val_auroc", model.near_miss_ratio->val_auroc()}, {"near_miss_designs", background.rows()},
                           {"feasible_designs", train.rows()}};
  model.report["delta"] = {{"method", "youden"}, {"value", youden.threshold}, {"val_tpr", youden.true_positive_rate},
                           {"val_fpr", youden.false_positive_rate}};
  model.report["at_5_percent_fpr"] = {{"threshold", at_5.threshold}, {"val_tpr", at_5.true_positive_rate}, {"val_fpr", at_5.false_positive_rate}};
}

const std::vector<int>& paper_layer_grid() {
  static const std::vector<int> grid{109, 200, 400, 749};
  return grid;
}

std::string FeasibilityModel::classifier_name() const {
  // The embedding is named where it is not the default, so that models on two embeddings stay apart.
  const graph::GraceEmbedding embedding = encoder.embedding();
  const bool named = embedding != graph::GraceEmbedding::surface_messages;
  if (near_miss_ratio) {
    return fmt::format("Feasibility model scored by its near-miss ratio (Gaussians on GRACE {}embeddings)", named ? graph::to_string(embedding) + " " : "");
  }
  const auto& c = flow.config();
  return fmt::format("GRACE + NF, {} base, {} layers{}", c.base == flow::FlowBase::resampled ? "resampled" : "Gaussian", c.blocks,
                     named ? ", " + graph::to_string(embedding) + " embedding" : "");
}

std::string FeasibilityModel::classifier_column() const {
  return near_miss_ratio ? "model_near_miss_ratio" : "nf_" + flow::to_string(flow.config().base);
}

}  // namespace feasiflow::analysis
