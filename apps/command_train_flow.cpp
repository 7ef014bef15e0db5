// train-flow: the feasibility model of a data set (the flows' layer search on an encoder's embeddings, δ, the domain, the near-miss ratio).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>

#include <memory>
#include <optional>

#include "analysis/model/feasibility_model.h"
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
            const std::vector<bool> val_labels = samples::feasible_labels(val);
            o->config.base = flow::flow_base_from_string(o->base);
            log_flow_epochs(o->training);
            o->training.group = &group;
            // One model per encoder (e.g. GRACE trained with several seeds); the best val AUROC of
            // the model's score is kept, as the layer search keeps its best flow.
            struct Candidate {
              analysis::FeasibilityModel model;
              Eigen::MatrixXd val_embeddings;
              double val_auroc = 0.0;
            };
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
            // The near-misses' geometry is made once and embedded by every encoder. Every rank makes
            // the same near-misses (deterministic, no planner); only rank 0 saves.
            std::vector<Eigen::MatrixXd> backgrounds;
            if (o->score == "near-miss-ratio") {
              std::vector<const geometry::Assembly*> designs;
              for (const auto& a : train) designs.push_back(&a.assembly);
              std::vector<const graph::GraceModel*> pointers;
              for (const graph::GraceModel& e : encoders) pointers.push_back(&e);
              spdlog::info("embedding up to {} near-misses of each of the {} feasible train designs", o->near_misses, designs.size());
              backgrounds = analysis::near_miss_embeddings(pointers, designs, o->near_misses, samples::dataset_robot(o->data).touch_tolerance_mm, geometry);
              if (backgrounds.front().rows() < 2) throw common::InputError(o->data, "train", "fewer than two near-miss designs could be made of its train designs");
            }
            const auto train_on = [&](std::size_t e) {
              const std::string& encoder_folder = o->encoders[e];
              graph::GraceModel& encoder = encoders[e];
              const Eigen::MatrixXd train_embeddings = encoder.embed(samples::graphs_of(train));
              Eigen::MatrixXd val_embeddings = encoder.embed(samples::graphs_of(val));
              spdlog::info("training flows ({} base) on {} {} embeddings of {}, validating on {}", o->base, train.size(),
                           graph::to_string(encoder.embedding()), encoder_folder, val.size());
              analysis::FeasibilityModel model = analysis::train_feasibility_model(
                  std::move(encoder), train_embeddings, val_embeddings, val_labels, o->config, o->layers, o->training,
                  [](const analysis::LayerCandidate& c) { spdlog::info("{}", analysis::to_string(c)); });
              model.report["provenance"] = {{"data", o->data}, {"encoder", encoder_folder}};
              model.catalog = catalog;
              model.robot = samples::dataset_robot(o->data);
              model.geometry = geometry;
              model.domain = analysis::fit_model_domain(samples::graphs_of(train), train_embeddings, val_embeddings,
                                                        model.flow.score(val_embeddings).log_q);
              if (!backgrounds.empty()) {
                analysis::use_near_miss_ratio(model, train_embeddings, backgrounds[e], val_embeddings, val_labels);
                spdlog::info("score: the near-miss ratio on {} near-misses (shrinkage {:g}, val AUROC {:.4f})", backgrounds[e].rows(),
                             model.near_miss_ratio->shrinkage(), model.near_miss_ratio->val_auroc());
              }
              const double val_auroc = model.near_miss_ratio ? model.near_miss_ratio->val_auroc() : model.report["val_auroc"].get<double>();
              return Candidate{std::move(model), std::move(val_embeddings), val_auroc};
            };
            std::optional<Candidate> kept;
            nlohmann::json search = nlohmann::json::array();
            for (std::size_t e = 0; e < o->encoders.size(); ++e) {
              Candidate c = train_on(e);
              search.push_back({{"encoder", o->encoders[e]}, {"val_auroc", c.val_auroc}});
              if (o->encoders.size() > 1) spdlog::info("encoder {}: val AUROC {:.4f} of the {}", o->encoders[e], c.val_auroc, c.model.score_name());
              if (!kept || c.val_auroc > kept->val_auroc) kept = std::move(c);
            }
            analysis::FeasibilityModel& model = kept->model;
            const Eigen::MatrixXd& val_embeddings = kept->val_embeddings;
            if (o->encoders.size() > 1) model.report["encoder_search"] = search;
            if (o->delta_at_fpr > 0.0) analysis::set_delta_at_false_positive_rate(model, val_embeddings, val_labels, o->delta_at_fpr);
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
