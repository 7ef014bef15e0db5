#include "analysis/model/model_training.h"

#include <spdlog/spdlog.h>

#include <stdexcept>

#include "analysis/model/model_domain.h"
#include "analysis/model/near_miss_background.h"
#include "common/input_error.h"

namespace feasiflow::analysis {

FeasibilityModel fit_feasibility_model(graph::GraceModel encoder, const std::vector<graph::GraceGraph>& train_graphs, const Eigen::MatrixXd& train,
                                       const Eigen::MatrixXd& val, const std::vector<bool>& val_feasible, const FlowSearch& search,
                                       const ModelRecord& record, const Eigen::MatrixXd* background) {
  FeasibilityModel model = train_feasibility_model(std::move(encoder), train, val, val_feasible, search.config, search.layers, search.options,
                                                   search.on_candidate);
  model.report["provenance"] = record.provenance;
  model.catalog = record.catalog;
  model.robot = record.robot;
  model.geometry = record.geometry;
  model.domain = fit_model_domain(train_graphs, train, val, model.flow.score(val).log_q);
  if (background) use_near_miss_ratio(model, train, *background, val, val_feasible);
  return model;
}

FeasibilityModel train_best_feasibility_model(std::vector<graph::GraceModel> encoders, const std::vector<std::string>& encoder_names,
                                              const std::vector<samples::LoadedAssembly>& train, const std::vector<samples::LoadedAssembly>& val,
                                              const ModelTraining& training, const ModelRecord& record) {
  if (encoders.empty() || encoders.size() != encoder_names.size()) throw std::invalid_argument("train_best_feasibility_model: one name per encoder");
  const std::vector<bool> val_labels = samples::feasible_labels(val);
  const std::vector<graph::GraceGraph> train_graphs = samples::graphs_of(train), val_graphs = samples::graphs_of(val);
  std::vector<Eigen::MatrixXd> backgrounds;
  if (training.near_misses) {
    std::vector<const geometry::Assembly*> designs;
    for (const auto& a : train) designs.push_back(&a.assembly);
    std::vector<const graph::GraceModel*> pointers;
    for (const graph::GraceModel& e : encoders) pointers.push_back(&e);
    spdlog::info("embedding up to {} near-misses of each of the {} feasible train designs", *training.near_misses, designs.size());
    backgrounds = near_miss_embeddings(pointers, designs, *training.near_misses, record.robot.touch_tolerance_mm, record.geometry);
    if (backgrounds.front().rows() < 2) throw common::InputError("train split", "", "fewer than two near-miss designs could be made of its designs");
  }
  std::optional<FeasibilityModel> kept;
  double kept_auroc = 0.0;
  Eigen::MatrixXd kept_val;
  nlohmann::json search = nlohmann::json::array();
  for (std::size_t e = 0; e < encoders.size(); ++e) {
    const Eigen::MatrixXd train_embeddings = encoders[e].embed(train_graphs), val_embeddings = encoders[e].embed(val_graphs);
    spdlog::info("training flows ({} base) on {} {} embeddings of {}, validating on {}", flow::to_string(training.flows.config.base), train.size(),
                 graph::to_string(encoders[e].embedding()), encoder_names[e], val.size());
    ModelRecord own = record;
    own.provenance["encoder"] = encoder_names[e];
    FeasibilityModel model = fit_feasibility_model(std::move(encoders[e]), train_graphs, train_embeddings, val_embeddings, val_labels, training.flows,
                                                   own, backgrounds.empty() ? nullptr : &backgrounds[e]);
    if (model.near_miss_ratio) {
      spdlog::info("score: the near-miss ratio on {} near-misses (shrinkage {:g}, val AUROC {:.4f})", backgrounds[e].rows(),
                   model.near_miss_ratio->shrinkage(), model.near_miss_ratio->val_auroc());
    }
    const double val_auroc = model.near_miss_ratio ? model.near_miss_ratio->val_auroc() : model.report["val_auroc"].get<double>();
    search.push_back({{"encoder", encoder_names[e]}, {"val_auroc", val_auroc}});
    if (encoders.size() > 1) spdlog::info("encoder {}: val AUROC {:.4f} of the {}", encoder_names[e], val_auroc, model.score_name());
    if (!kept || val_auroc > kept_auroc) {
      kept = std::move(model);
      kept_auroc = val_auroc;
      kept_val = val_embeddings;
    }
  }
  if (encoders.size() > 1) kept->report["encoder_search"] = search;
  if (training.delta_at_fpr > 0.0) set_delta_at_false_positive_rate(*kept, kept_val, val_labels, training.delta_at_fpr);
  return std::move(*kept);
}

}  // namespace feasiflow::analysis
