// train-flow: the feasibility model of a data set (the flows' layer search on an encoder's embeddings, δ, the domain, the near-miss ratio).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>

#include <memory>
#include <optional>

#include "analysis/model/feasibility_model.h"
#include "analysis/model/model_training.h"
#include "analysis/model/near_miss_background.h"
#include "apps/commands.h"
#include "apps/mpi_world.h"
#include "apps/number_checks.h"
#include "apps/progress.h"
#include "common/distributed/training_group.h"
#include "common/input_error.h"
#include "common/limits.h"

#include "apps/flow_options.h"

namespace feasiflow::apps {

Command add_train_flow_command(CLI::App& app) {
  struct Options {
    std::string data, out, base = "gaussian", embedding;
    std::vector<std::string> encoders;
    std::vector<int> layers = analysis::paper_layer_grid();
    flow::FlowConfig config;
    flow::FlowTrainingOptions training = analysis::feasibility_flow_training();
    int threads = 0;
    double delta_at_fpr = 0.0;
    std::string score = "log-q";
    int near_misses = analysis::kNearMissVariants;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("train-flow", "Train the normalizing flow on the GRACE embeddings of the feasible train assemblies; "
                                                   "pick the layer count and the threshold δ on the val split.");
  sub->add_option("--data", o->data, "data set folder (manifest.csv)")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--encoder", o->encoders,
                  "GRACE model folder (from train-grace); several (comma-separated or repeated, e.g. GRACE trained with other seeds): "
                  "a model on each, the best val AUROC of its score kept")
      ->required()->delimiter(',')->check(CLI::ExistingDirectory);
  sub->add_option("--out", o->out, "feasibility model folder to write (model.json, encoder/, flow/)")->required();
  sub->add_option("--base", o->base, "base distribution")->check(CLI::IsMember({"gaussian", "resampled"}))->capture_default_str();
  sub->add_option("--layers", o->layers, "coupling-block counts to try; the best val AUROC wins")
      ->delimiter(',')->check(whole_int(1))->capture_default_str();
  sub->add_option("--embedding", o->embedding, "the flow's input: surface_messages, surface_messages_spread, surface_messages_extremes or part_mean (default: the encoder's own)")
      ->check(CLI::IsMember(graph::grace_embedding_names()));
  sub->add_option("--delta-at-fpr", o->delta_at_fpr,
                  "δ for a target false-positive rate on val (e.g. 0.05: the highest val TPR at most 5 % val FPR) instead of Youden's J")
      ->check(real_number(1e-6, 0.999999));
  sub->add_option("--score", o->score,
                  "what δ is a threshold on: log-q (the flow's, the paper's) or near-miss-ratio (log N_feasible − log N_near-miss of the "
                  "embedding, two Gaussians: one on the feasible train designs, one on near-misses of them with one part moved 5–20 mm)")
      ->check(CLI::IsMember({"log-q", "near-miss-ratio"}))
      ->capture_default_str();
  sub->add_option("--near-misses", o->near_misses, "with --score near-miss-ratio: near-miss designs per feasible train design")
      ->check(whole_int(1, 100))
      ->capture_default_str();
  add_flow_training_options(sub, o->config, o->training, o->threads);
  return {sub, [o, sub] {
            analysis::FeasibilityModel::check_folder(o->out, "--out");
            graph::set_torch_threads(o->threads);
            for (int blocks : o->layers) common::check_limit("flow_blocks", blocks, "--layers", "", "the flow's block count");
            if (o->score != "near-miss-ratio" && sub->count("--near-misses") > 0) {
              throw common::InputError("--near-misses", "", "only with --score near-miss-ratio");
            }
            // Under mpirun the ranks train every flow data-parallel (each its share of every batch)
            // and rank 0 writes the model.
            const common::TrainingGroup group = launch_training_group();
            // The geometry options every embedding of the model is made with (the model records them).
            const geometry::GeometryOptions geometry;
            const auto train = load_split(o->data, "train", true, geometry), val = load_split(o->data, "val", false, geometry);
            if (train.empty()) throw common::InputError(o->data + "/manifest.csv", "split", "no train assemblies");
            if (val.empty()) throw common::InputError(o->data + "/manifest.csv", "split", "no val assemblies");
            o->config.base = flow::flow_base_from_string(o->base);
            log_flow_epochs(o->training);
            o->training.group = &group;
            // Every encoder is loaded and checked against the data set's catalog before any training.
            const common::PartCatalog catalog = analysis::model_catalog(samples::dataset_catalog(o->data));
            std::vector<graph::GraceModel> encoders;
            for (const std::string& encoder_folder : o->encoders) {
              graph::GraceModel encoder = graph::GraceModel::load(encoder_folder);
              if (!o->embedding.empty()) encoder.set_embedding(graph::grace_embedding_from_string(o->embedding));
              if (catalog.type_names() != encoder.part_types()) {
                throw common::InputError(encoder_folder + "/model.json", "config.part_types",
                                         "the encoder was trained on another catalog than the data set's (" + catalog.name + ")");
              }
              encoders.push_back(std::move(encoder));
            }
            analysis::ModelTraining training;
            training.flows = {o->config, o->layers, o->training, [](const analysis::LayerCandidate& c) { spdlog::info("{}", analysis::to_string(c)); }};
            if (o->score == "near-miss-ratio") training.near_misses = o->near_misses;
            training.delta_at_fpr = o->delta_at_fpr;
            // Every rank trains (the flows data-parallel) and makes the same near-misses; rank 0 saves.
            const analysis::FeasibilityModel model = analysis::train_best_feasibility_model(
                std::move(encoders), o->encoders, train, val, training,
                {catalog, samples::dataset_robot(o->data), geometry, {{"data", o->data}}});
            if (group.rank() != 0) return 0;
            model.save(o->out);
            spdlog::info("kept {}{} layers (val AUROC {:.4f}); δ = {:.3f} on {} ({}: val TPR {:.3f}, FPR {:.3f}); wrote {}",
                         o->encoders.size() > 1 ? "the encoder " + model.report["provenance"]["encoder"].get<std::string>() + ", " : "",
                         model.flow.config().blocks, model.report["val_auroc"].get<double>(), model.delta, model.score_name(),
                         o->delta_at_fpr > 0.0 ? fmt::format("at most {:g} val FPR", o->delta_at_fpr) : std::string("Youden"),
                         model.report["delta"]["val_tpr"].get<double>(), model.report["delta"]["val_fpr"].get<double>(), o->out);
            return 0;
          }};
}

}  // namespace feasiflow::apps
