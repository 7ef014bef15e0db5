// train-flow, score, evaluate and experiment: the normalizing-flow feasibility classifier.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>

#include "analysis/experiment/table1_experiment.h"
#include "analysis/model/ensemble_model.h"
#include "analysis/model/feasibility_model.h"
#include "analysis/model/near_miss_background.h"
#include "apps/commands.h"
#include "apps/design_names.h"
#include "apps/geometry_options.h"
#include "apps/mpi_world.h"
#include "apps/number_checks.h"
#include "apps/progress.h"
#include "apps/switch_option.h"
#include "common/distributed/training_group.h"
#include "common/input_error.h"
#include "common/limits.h"
#include "common/output_schema.h"
#include "geometry/geometry_options_json.h"
#include "graph/planner/robot_config.h"

namespace feasiflow::apps {

namespace {

// Options shared by train-flow and experiment: the flow's shape and its training.
void add_flow_training_options(CLI::App* sub, flow::FlowConfig& config, flow::FlowTrainingOptions& training, int& threads) {
  sub->add_option("--hidden", config.hidden, "coupling MLP hidden channels")->check(whole_int(1, 4096))->capture_default_str();
  sub->add_flag("--act-norm", config.act_norm, "ActNorm before each coupling");
  add_switch(sub, "standardise", config.standardise_input, "standardise the flow's input with the training set's mean and std, a fixed first layer",
             "the flow sees the embedding as it is");
  sub->add_option("--epochs", training.epochs, "most epochs per flow")->check(whole_int(1))->capture_default_str();
  sub->add_option("--patience", training.patience, "epochs without a better val AUROC before stopping")->check(whole_int(1))->capture_default_str();
  sub->add_option("--batch-size", training.batch_size, "vectors per step")->check(whole_int(1))->capture_default_str();
  sub->add_option("--lr", training.learning_rate, "Adam learning rate")->check(positive_real())->capture_default_str();
  sub->add_option("--seed", training.seed, "random seed")->check(whole_number(0))->capture_default_str();
  sub->add_option("--noise", training.input_noise, "training noise, a fraction of each coordinate's std")
      ->check(real_number(0.0))->capture_default_str();
  sub->add_option("--threads", threads, "LibTorch threads (0: its default)")->check(whole_int(0))->capture_default_str();
}

void log_flow_epochs(flow::FlowTrainingOptions& training) {
  training.on_epoch = [](const flow::FlowEpochReport& r) {
    // A val log q that is not finite rates the epoch worst (never a silent score): say so.
    const std::string val = std::isfinite(r.val_score) ? fmt::format("val AUROC {:.4f}", r.val_score) : "val log q not finite";
    spdlog::info("  epoch {:3d}: train NLL {:.3f} ({:.4f} bits/dim), {}, {:.1f} s{}{}", r.epoch, r.train_nll, r.train_bits_per_dim, val,
                 r.seconds, r.best ? " (best)" : "",
                 r.skipped_steps ? fmt::format(", {} non-finite steps skipped", r.skipped_steps) : "");
  };
}

std::vector<std::string> ids_of(const std::vector<samples::LoadedAssembly>& assemblies) {
  std::vector<std::string> ids;
  for (const auto& a : assemblies) ids.push_back(a.row.id);
  return ids;
}

}  // namespace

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

Command add_score_command(CLI::App& app) {
  struct Options {
    std::vector<std::string> assemblies;
    std::string model;
    bool json = false;
    std::string flow_weights = "float32";
    geometry::GeometryOptions geometry;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("score", "Score assembly designs: the model's score of their embedding (log q with its base and "
                                              "log-det terms, or the near-miss ratio) against δ, or outside the model's domain. Exit code 0 if all are predicted feasible, 3 if any inside the "
                                              "domain is not, else 5 if any is outside it.");
  sub->add_option("assemblies", o->assemblies, "assembly folders or assembly.json files")->required();
  sub->add_option("--model", o->model, "feasibility model folder (from train-flow or experiment), or an ensemble's (from ensemble)")->required();
  sub->add_flag("--json", o->json, "print JSON: per assembly the score, log q and its terms, δ and the verdict (an ensemble: its members' scores)");
  sub->add_option("--flow-weights", o->flow_weights,
                  "the flow's coupling weights as scored: float32 as trained, or fp16/bf16 (half the bytes: about 2.5x faster for one design "
                  "of a deep flow, log q changed in its last digits)")
      ->check(CLI::IsMember({"float32", "fp16", "bf16"}))
      ->capture_default_str();
  add_geometry_options(sub, o->geometry, true);
  return {sub, [o, sub] {
            // Under mpirun each rank scores its block of designs (whole encoder batches, so the
            // numbers are those of one process) and rank 0 prints them all in input order.
            const auto work = [&](const RankShare share) {
              // One model, or an ensemble of several (ensemble.json): its members' scores beside.
              std::vector<analysis::FeasibilityModel> single;
              std::optional<analysis::EnsembleModel> ensemble;
              if (analysis::EnsembleModel::is_ensemble(o->model)) {
                ensemble = analysis::EnsembleModel::load(o->model);
              } else {
                single.push_back(analysis::FeasibilityModel::load(o->model));
              }
              std::vector<analysis::FeasibilityModel>& models = ensemble ? ensemble->members : single;
              if (o->flow_weights != "float32") {
                for (analysis::FeasibilityModel& model : models) {
                  try {
                    model.flow.set_inference_precision(o->flow_weights == "fp16" ? flow::WeightPrecision::float16 : flow::WeightPrecision::bfloat16);
                  } catch (const std::invalid_argument&) {
                    throw common::InputError(o->model, "--flow-weights", "a weight of the flow does not fit " + o->flow_weights + " (use bf16)");
                  }
                }
              }
              const std::vector<std::string> mine(o->assemblies.begin() + static_cast<std::ptrdiff_t>(share.begin),
                                                  o->assemblies.begin() + static_cast<std::ptrdiff_t>(share.end));
              const auto loaded = samples::load_assembly_paths(mine, model_geometry(sub, o->geometry, models.front().geometry));
              std::vector<analysis::EnsembleScore> scores;
              if (ensemble) {
                scores = ensemble->score(samples::graphs_of(loaded), ids_of(loaded));
              } else {
                for (analysis::FeasibilityScore& s : single.front().score(samples::graphs_of(loaded), ids_of(loaded))) scores.push_back({std::move(s), {}});
              }
              const std::string score_name = ensemble ? ensemble->score_name() : single.front().score_name();
              const double delta = ensemble ? ensemble->delta : single.front().delta;
              nlohmann::json rows = nlohmann::json::array();
              const std::vector<std::string> names = design_display_names(ids_of(loaded), mine);
              for (std::size_t i = 0; i < loaded.size(); ++i) {
                const auto& s = scores[i].combined;
                // A design is named by its assembly.json name and the path it was given as; the
                // verdict is null outside the domain, where the score says nothing.
                const std::string& name = names[i];
                nlohmann::json row = {{"design", loaded[i].row.id}, {"path", mine[i]}, {"score", s.score}, {"score_name", score_name},
                                      {"log_q", s.log_q}, {"base", s.base}, {"log_det", s.log_det}, {"delta", delta},
                                      {"feasible", s.out_of_domain.empty() ? nlohmann::json(s.feasible) : nlohmann::json()},
                                      {"status", analysis::status(s)}, {"out_of_domain", s.out_of_domain},
                                      {"text", fmt::format("{}: {}: {}", name, analysis::score_text(s, score_name, delta), analysis::verdict_text(s))}};
                if (ensemble) row["member_scores"] = scores[i].member_scores;
                rows.push_back(std::move(row));
              }
              bool has_domain = true;
              for (const analysis::FeasibilityModel& model : models) has_domain = has_domain && model.domain.has_value();
              return nlohmann::json{{"rows", rows}, {"has_domain", has_domain}}.dump();
            };
            const auto finish = [&](const std::vector<std::string>& ranks) {
              nlohmann::json out = nlohmann::json::array();
              bool any_infeasible = false, any_outside = false, has_domain = true;
              for (const std::string& bytes : ranks) {
                const nlohmann::json part = nlohmann::json::parse(bytes);
                has_domain = has_domain && part.at("has_domain").get<bool>();
                for (nlohmann::json row : part.at("rows")) {
                  const bool outside = !row.at("out_of_domain").empty();
                  any_outside = any_outside || outside;
                  any_infeasible = any_infeasible || (!outside && !row.at("feasible").get<bool>());
                  if (!o->json) std::cout << row.at("text").get<std::string>() << "\n";
                  row.erase("text");
                  out.push_back(std::move(row));
                }
              }
              if (o->json) std::cout << common::with_schema("score", {{"model", o->model}, {"designs", out}}).dump(2) << "\n";
              if (!has_domain) spdlog::warn("{}: the model records no domain (made before domains): designs unlike its training ones are not flagged", o->model);
              return any_infeasible ? 3 : any_outside ? 5 : 0;
            };
            return run_across_ranks(o->assemblies.size(), graph::kEmbeddingBatchDesigns, work, finish);
          }};
}

Command add_fit_domain_command(CLI::App& app) {
  struct Options {
    std::string model, data;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("fit-domain", "Record in a feasibility model what it was trained on (part types, part counts and sizes, "
                                                   "the validation designs' log q and embedding distances) from its data set, for a model "
                                                   "made before models recorded it; rewrites model.json only.");
  sub->add_option("--model", o->model, "feasibility model folder")->required();
  sub->add_option("--data", o->data, "the data set it was trained on (its train and val splits)")->required()->check(CLI::ExistingDirectory);
  return {sub, [o] {
            analysis::FeasibilityModel model = analysis::FeasibilityModel::load(o->model);
            const auto train = load_split(o->data, "train", true), val = load_split(o->data, "val", false);
            if (train.empty()) throw common::InputError(o->data + "/manifest.csv", "split", "no train assemblies");
            if (val.empty()) throw common::InputError(o->data + "/manifest.csv", "split", "no val assemblies");
            const Eigen::MatrixXd train_embeddings = model.embed(samples::graphs_of(train)), val_embeddings = model.embed(samples::graphs_of(val));
            model.domain = analysis::fit_model_domain(samples::graphs_of(train), train_embeddings, val_embeddings,
                                                      model.flow.score(val_embeddings).log_q);
            model.save_description(o->model);
            const analysis::ModelDomain& d = *model.domain;
            spdlog::info("{}: trained on {} parts of {}, {:.0f}–{:.0f} mm long; validation log q from {:.1f} (median {:.1f})", o->model,
                         d.min_parts == d.max_parts ? std::to_string(d.min_parts) : fmt::format("{}–{}", d.min_parts, d.max_parts),
                         fmt::join(d.part_types, ", "), d.min_part_length_mm, d.max_part_length_mm, d.val_log_q_min, d.val_log_q_median);
            return 0;
          }};
}

Command add_ensemble_command(CLI::App& app) {
  struct Options {
    std::string data, out;
    std::vector<std::string> models;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("ensemble", "Make one model of several (e.g. near-miss ratio models on GRACE trainings of other seeds): each "
                                                 "member's score standardised by its mean and deviation over the data set's val designs, "
                                                 "averaged, δ by Youden's J on val — the ensemble row of evaluate, as a model score takes.");
  sub->add_option("--data", o->data, "the data set the members were trained on (its val split)")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--model", o->models, "a member's feasibility model folder (at least two)")->required();
  sub->add_option("--out", o->out, "the ensemble's folder (ensemble.json, member_<k>/)")->required();
  return {sub, [o] {
            if (o->models.size() < 2) throw common::InputError("--model", "", "an ensemble needs at least two models");
            analysis::EnsembleModel::check_folder(o->out, "--out");
            const auto val = load_split(o->data, "val", false);
            if (val.empty()) throw common::InputError(o->data + "/manifest.csv", "split", "no val assemblies");
            const std::vector<bool> labels = samples::feasible_labels(val);
            if (std::count(labels.begin(), labels.end(), true) == 0 || std::count(labels.begin(), labels.end(), false) == 0) {
              throw common::InputError(o->data + "/manifest.csv", "feasible", "the val split needs feasible and infeasible designs for δ");
            }
            std::vector<analysis::FeasibilityModel> members;
            for (const std::string& m : o->models) members.push_back(analysis::FeasibilityModel::load(m));
            const analysis::EnsembleModel e = analysis::EnsembleModel::fit(std::move(members), o->models, samples::graphs_of(val), ids_of(val), labels);
            e.save(o->out);
            spdlog::info("the ensemble of {} models: val AUROC {:.4f}; δ = {:.3f} (Youden: val TPR {:.3f}, FPR {:.3f}); wrote {}", o->models.size(),
                         e.report["val_auroc"].get<double>(), e.delta, e.report["delta"]["val_tpr"].get<double>(),
                         e.report["delta"]["val_fpr"].get<double>(), o->out);
            return 0;
          }};
}

Command add_evaluate_command(CLI::App& app) {
  struct Options {
    std::string data, out;
    std::vector<std::string> models;
    int near_misses = analysis::kNearMissVariants;
    bool ensemble = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("evaluate", "Score the test split with every classifier (each --model, OC-SVM and GRACE "
                                                 "sequencing on the first model's encoder); write table1.md, results.json, scores.csv.");
  sub->add_option("--data", o->data, "data set folder (manifest.csv)")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--model", o->models, "feasibility model folder (repeat for several)")->required();
  sub->add_option("--out", o->out, "folder for table1.md, results.json, scores.csv")->required();
  sub->add_option("--near-misses", o->near_misses,
                  "near-miss designs per feasible train design (one part moved 5–20 mm) for the likelihood-ratio row; 0: no such row")
      ->check(whole_int(0, 100))
      ->capture_default_str();
  sub->add_flag("--ensemble", o->ensemble,
                "a row more: the models' ensemble (each model's scores standardised over the val designs, then averaged; "
                "e.g. models on several GRACE trainings)");
  return {sub, [o] {
            if (o->ensemble && o->models.size() < 2) throw common::InputError("--ensemble", "", "needs at least two --model");
            // Under mpirun each rank loads and measures its block of every split (whole encoder
            // batches, so the numbers are those of one process); rank 0 joins the blocks, fits and
            // scores the classifiers and writes the files.
            const std::vector<std::pair<std::string, bool>> splits{{"train", true}, {"val", false}, {"test", false}};
            std::vector<std::vector<samples::ManifestRow>> rows;
            for (const auto& [split, feasible_only] : splits) {
              rows.push_back(samples::manifest_rows(o->data, split, feasible_only));
              if (rows.back().empty()) throw common::InputError(o->data + "/manifest.csv", "split", "a train, val and test split are needed");
            }
            samples::feasible_labels(rows[1]);  // a design without a label: refused before any work
            samples::feasible_labels(rows[2]);
            std::vector<analysis::FeasibilityModel> models;
            for (const auto& m : o->models) models.push_back(analysis::FeasibilityModel::load(m));
            // The designs' geometry is derived once, with the models' options: they must agree.
            const geometry::GeometryOptions geometry = models.front().geometry;
            for (std::size_t m = 1; m < models.size(); ++m) {
              if (!geometry::same_geometry_options(models[m].geometry, geometry)) {
                throw common::InputError(o->models[m], "geometry", "its geometry options differ from " + o->models.front() + "'s: evaluate them apart");
              }
            }
            std::vector<const analysis::FeasibilityModel*> pointers;
            for (const auto& m : models) pointers.push_back(&m);
            const graph::RobotConfig robot = samples::dataset_robot(o->data);
            const common::PartCatalog catalog = samples::dataset_catalog(o->data);
            const MpiWorld& world = MpiWorld::get();
            const auto work = [&](RankShare) {
              nlohmann::json blocks = nlohmann::json::array();
              for (std::size_t s = 0; s < splits.size(); ++s) {
                const RankShare share = world.share(rows[s].size(), graph::kEmbeddingBatchDesigns);
                const std::vector<samples::ManifestRow> mine(rows[s].begin() + static_cast<std::ptrdiff_t>(share.begin),
                                                             rows[s].begin() + static_cast<std::ptrdiff_t>(share.end));
                std::unique_ptr<Progress> progress;
                const auto loaded = samples::load_rows(
                    o->data, mine,
                    [&](std::size_t, std::size_t total) {
                      if (!progress) progress = std::make_unique<Progress>("loading " + splits[s].first, total);
                      progress->step();
                    },
                    geometry);
                progress.reset();
                const std::string bytes = analysis::measurements_to_bytes(
                    analysis::measure_designs(pointers, loaded, robot, catalog, s > 0, s == 0 ? o->near_misses : 0, geometry));
                blocks.push_back(nlohmann::json::binary(std::vector<std::uint8_t>(bytes.begin(), bytes.end())));
              }
              const std::vector<std::uint8_t> cbor = nlohmann::json::to_cbor(blocks);
              return std::string(cbor.begin(), cbor.end());
            };
            const auto finish = [&](const std::vector<std::string>& ranks) {
              std::vector<std::vector<analysis::DesignMeasurements>> per_split(splits.size());
              for (const std::string& bytes : ranks) {
                const nlohmann::json blocks = nlohmann::json::from_cbor(bytes);
                for (std::size_t s = 0; s < splits.size(); ++s) {
                  const auto& binary = blocks.at(s).get_binary();
                  per_split[s].push_back(analysis::measurements_from_bytes(std::string(binary.begin(), binary.end())));
                }
              }
              analysis::Evaluation e =
                  analysis::evaluate_measurements(pointers, analysis::join_measurements(per_split[0]), analysis::join_measurements(per_split[1]),
                                                  analysis::join_measurements(per_split[2]), catalog);
              if (o->ensemble) analysis::add_model_ensemble(e, 0, pointers.size());
              analysis::write_evaluation(e, {{"data", o->data}, {"models", o->models}}, o->out);
              std::cout << analysis::table1_markdown(e, analysis::evaluation_metrics(e));
              spdlog::info("wrote {}/table1.md, results.json, scores.csv", o->out);
              return 0;
            };
            // One item per rank: each takes its shares of the splits itself.
            return run_across_ranks(static_cast<std::size_t>(world.size()), 1, work, finish);
          }};
}

Command add_experiment_command(CLI::App& app) {
  struct Options {
    std::string out, catalog, robot, embedding = graph::to_string(graph::GraceTrainingOptions().embedding);
    std::vector<std::string> ratio_embeddings;
    bool small = false, edge_messages = true, standardise = true, matched_pairs = true, near_miss_ratio = true;
    std::vector<int> parts, counts, gaussian_layers, resampled_layers, ratio_layers;
    int grace_epochs = 0, flow_epochs = 0, threads = 0, grace_trainings = 1;
    double flow_lr = 0.0, flow_noise = analysis::feasibility_flow_training().input_noise;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("experiment", "Run one of the paper's experiments from nothing.");
  sub->require_subcommand(1);
  CLI::App* table1 = sub->add_subcommand("table1", "Generate the data set, train GRACE, train both flows with the layer search, "
                                                   "evaluate every classifier (Table 1): of the paper's parts, or of any catalog (--catalog).");
  table1->add_option("--out", o->out, "output folder (data/, grace/, nf_gaussian/, nf_resampled/, near_miss_ratio/, table1.md, …)")->required();
  table1->add_flag("--small", o->small, "a preset that finishes in minutes: 300 + 150 designs, 8/16- and 4-layer flows");
  table1->add_option("--catalog", o->catalog, "catalog.json of the parts to compose (default: the built-in profiles and their generator)")
      ->check(CLI::ExistingFile);
  table1->add_option("--robot", o->robot, "the robot cell that labels the designs: paper (default), general, or a cell file (docs/robot-cells.md)");
  table1->add_option("--parts", o->parts, "part counts (default 5,6)")->delimiter(',')->check(whole_int(1, 12));
  // The defaults are the preset's: the paper's size, or --small.
  const analysis::Table1Options paper, small = analysis::Table1Options::small();
  table1->add_option("--counts", o->counts, fmt::format("designs per part count (default {}; {} with --small)", fmt::join(paper.dataset.counts, ","),
                                                        fmt::join(small.dataset.counts, ",")))
      ->delimiter(',')
      ->check(whole_int(2));
  table1->add_option("--gaussian-layers", o->gaussian_layers,
                     fmt::format("layer counts to try with the Gaussian base (default {}; {} with --small)", fmt::join(paper.gaussian_layers, ","),
                                 fmt::join(small.gaussian_layers, ",")))
      ->delimiter(',')
      ->check(whole_int(1));
  table1->add_option("--resampled-layers", o->resampled_layers,
                     fmt::format("layer counts to try with the resampled base (default {}; {} with --small)", fmt::join(paper.resampled_layers, ","),
                                 fmt::join(small.resampled_layers, ",")))
      ->delimiter(',')
      ->check(whole_int(1));
  table1->add_option("--grace-epochs", o->grace_epochs, fmt::format("most GRACE epochs (default {}; {} with --small)", paper.grace.epochs, small.grace.epochs))
      ->check(whole_int(1));
  table1->add_option("--grace-trainings", o->grace_trainings,
                     "GRACE trainings (seeds 1, 2, …): near-miss ratio models on each and their ensemble")
      ->check(whole_int(1, 16))
      ->capture_default_str();
  add_switch(table1, "near-miss-ratio", o->near_miss_ratio, "models scored by the near-miss ratio on each GRACE training (near_miss_ratio/, …)",
             "no near-miss ratio models (nor their ensemble)");
  table1->add_option("--ratio-layers", o->ratio_layers, "layer counts to try for the near-miss ratio models' flows (default 109; 4 with --small)")
      ->delimiter(',')
      ->check(whole_int(1));
  table1->add_option("--ratio-embeddings", o->ratio_embeddings,
                     "the near-miss ratio models' inputs, a model on each (default surface_messages_spread,surface_messages_extremes)")
      ->delimiter(',')
      ->check(CLI::IsMember(graph::grace_embedding_names()));
  add_switch(table1, "edge-messages", o->edge_messages, "GRACE with edge features in the surface layers' messages", "the reference GRACE network");
  table1->add_option("--embedding", o->embedding, "the flows' input: surface_messages, surface_messages_spread, surface_messages_extremes or part_mean (the reference)")
      ->check(CLI::IsMember(graph::grace_embedding_names()))
      ->capture_default_str();
  add_switch(table1, "standardise", o->standardise, "standardise each flow's input with the training set's mean and std",
             "the flows see the embeddings as they are");
  table1->add_option("--flow-epochs", o->flow_epochs,
                     fmt::format("most epochs per flow (default {}; {} with --small)", paper.flow_training.epochs, small.flow_training.epochs))
      ->check(whole_int(1));
  table1->add_option("--flow-lr", o->flow_lr,
                     fmt::format("flow learning rate (default {:g}; {:g} with --small)", paper.flow_training.learning_rate, small.flow_training.learning_rate))
      ->check(positive_real());
  table1->add_option("--flow-noise", o->flow_noise, "flow training noise, a fraction of each coordinate's std")
      ->check(real_number(0.0))
      ->capture_default_str();
  table1->add_option("--threads", o->threads, "threads (0: all cores)")->check(whole_int(0))->capture_default_str();
  add_off_flag(table1, "unpaired", o->matched_pairs, "a data set of random designs, not matched pairs (generator version 1)");
  return {sub, [o, table1] {
            analysis::Table1Options options = o->small ? analysis::Table1Options::small() : analysis::Table1Options();
            if (!o->parts.empty()) {
              if (o->counts.size() != o->parts.size()) throw common::InputError("--counts", "", "one count per part count of --parts");
              options.dataset.part_counts = o->parts;
            }
            if (!o->counts.empty()) {
              if (o->counts.size() != options.dataset.part_counts.size()) {
                throw common::InputError("--counts", "", "one count per part count (5 and 6)");
              }
              options.dataset.counts = o->counts;
            }
            std::int64_t designs = 0;
            for (int c : options.dataset.counts) designs += c;
            common::check_limit("designs", designs, "--counts", "", "the designs asked for");
            for (int blocks : o->gaussian_layers) common::check_limit("flow_blocks", blocks, "--gaussian-layers", "", "the flow's block count");
            for (int blocks : o->resampled_layers) common::check_limit("flow_blocks", blocks, "--resampled-layers", "", "the flow's block count");
            if (!o->robot.empty()) options.dataset.robot = graph::robot_config_named(o->robot);
            if (!o->catalog.empty()) samples::use_catalog(options.dataset, common::read_part_catalog(o->catalog));
            if (!o->gaussian_layers.empty()) options.gaussian_layers = o->gaussian_layers;
            if (!o->resampled_layers.empty()) options.resampled_layers = o->resampled_layers;
            for (int blocks : o->ratio_layers) common::check_limit("flow_blocks", blocks, "--ratio-layers", "", "the flow's block count");
            if (!o->ratio_layers.empty()) options.ratio_layers = o->ratio_layers;
            if (!o->near_miss_ratio) {
              for (const char* flag : {"--grace-trainings", "--ratio-layers", "--ratio-embeddings"}) {
                if (table1->count(flag) > 0) throw common::InputError(flag, "", "serves the near-miss ratio models: not with --no-near-miss-ratio");
              }
              options.ratio_layers.clear();
            }
            for (std::size_t i = 0; i < o->ratio_embeddings.size(); ++i) {
              if (std::find(o->ratio_embeddings.begin(), o->ratio_embeddings.begin() + static_cast<std::ptrdiff_t>(i), o->ratio_embeddings[i]) !=
                  o->ratio_embeddings.begin() + static_cast<std::ptrdiff_t>(i)) {
                throw common::InputError("--ratio-embeddings", "", o->ratio_embeddings[i] + " named twice");
              }
            }
            options.grace_trainings = o->grace_trainings;
            if (!o->ratio_embeddings.empty()) {
              options.ratio_embeddings.clear();
              for (const std::string& name : o->ratio_embeddings) options.ratio_embeddings.push_back(graph::grace_embedding_from_string(name));
            }
            if (o->grace_epochs) options.grace.epochs = o->grace_epochs;
            options.grace.edge_messages = o->edge_messages;
            options.grace.embedding = graph::grace_embedding_from_string(o->embedding);
            options.flow.standardise_input = o->standardise;
            if (o->flow_epochs) options.flow_training.epochs = o->flow_epochs;
            if (o->flow_lr > 0) options.flow_training.learning_rate = o->flow_lr;
            options.flow_training.input_noise = o->flow_noise;
            // The flags of the flows apply to the near-miss ratio models' flows too.
            if (o->flow_epochs) options.ratio_flow_training.epochs = o->flow_epochs;
            if (o->flow_lr > 0) options.ratio_flow_training.learning_rate = o->flow_lr;
            options.ratio_flow_training.input_noise = o->flow_noise;
            options.dataset.threads = o->threads;
            options.dataset.matched_pairs = o->matched_pairs;
            graph::set_torch_threads(o->threads);
            options.grace.on_epoch = [](const graph::GraceEpochReport& r) {
              spdlog::info("  GRACE epoch {:3d}: loss {:.4f}, val step accuracy {:.4f}, {:.1f} s", r.epoch, r.train_loss,
                           r.val_step_accuracy, r.seconds);
            };
            log_flow_epochs(options.flow_training);
            log_flow_epochs(options.ratio_flow_training);
            const analysis::Evaluation e =
                analysis::run_table1_experiment(options, o->out, [](const std::string& message) { spdlog::info("{}", message); });
            std::cout << analysis::table1_markdown(e, analysis::evaluation_metrics(e));
            spdlog::info("wrote {}/table1.md, results.json, scores.csv", o->out);
            return 0;
          }};
}

}  // namespace feasiflow::apps
