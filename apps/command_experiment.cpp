// experiment table1: the paper's experiment from nothing.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdint>
#include <iostream>
#include <memory>

#include "analysis/experiment/table1_experiment.h"
#include "analysis/model/feasibility_model.h"
#include "apps/commands.h"
#include "apps/number_checks.h"
#include "apps/switch_option.h"
#include "common/input_error.h"
#include "common/limits.h"
#include "graph/planner/robot_config.h"

#include "apps/flow_options.h"

namespace feasiflow::apps {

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
