// train-grace: the GRACE encoder trained on a data set's feasible sequences.
#include <spdlog/spdlog.h>

#include <memory>

#include "apps/commands.h"
#include "apps/mpi_world.h"
#include "apps/number_checks.h"
#include "apps/progress.h"
#include "apps/switch_option.h"
#include "common/distributed/training_group.h"
#include "graph/encoder/grace_model.h"
#include "samples/dataset/dataset_reading.h"

namespace feasiflow::apps {

namespace {

using samples::LoadedAssembly;

std::vector<graph::GraceTrainingAssembly> training_set(const std::vector<LoadedAssembly>& loaded) {
  std::vector<graph::GraceTrainingAssembly> out;
  for (const auto& a : loaded) {
    if (a.assembly.label && a.assembly.label->feasible) out.push_back({a.row.id, a.graph, a.assembly.label->sequences});
  }
  return out;
}

}  // namespace

Command add_train_grace_command(CLI::App& app) {
  struct Options {
    std::string data, out, embedding = graph::to_string(graph::GraceTrainingOptions().embedding);
    graph::GraceTrainingOptions training;
    int threads = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("train-grace", "Train the GRACE encoder on the feasible sequences of a data set's train split "
                                                    "(early stopping on the val split's step accuracy).");
  sub->add_option("--data", o->data, "data set folder (manifest.csv)")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--out", o->out, "model folder to write (model.json, grace.pt)")->required();
  sub->add_option("--epochs", o->training.epochs, "most epochs")->check(whole_int(1))->capture_default_str();
  sub->add_option("--patience", o->training.patience, "epochs without a better val accuracy before stopping")->check(whole_int(1))->capture_default_str();
  sub->add_option("--batch-size", o->training.batch_size, "states per step")->check(whole_int(1))->capture_default_str();
  sub->add_option("--lr", o->training.learning_rate, "Adam learning rate")->check(positive_real())->capture_default_str();
  sub->add_option("--hidden", o->training.hidden, "hidden channels (part embedding size)")->check(whole_int(1, 4096))->capture_default_str();
  add_switch(sub, "edge-messages", o->training.edge_messages,
             "edge features (distances, contact areas) in the surface layers' messages, not only in their attention", "the reference network");
  sub->add_option("--embedding", o->embedding,
                  "what the model embeds a design as: surface_messages (the mean of the last surface layer's output before its "
                  "instance norm), surface_messages_spread (that mean and the same values' standard deviation over the surfaces), "
                  "surface_messages_extremes (both and the same values' maximum and minimum) "
                  "or part_mean (the reference: the mean of the final part embeddings)")
      ->check(CLI::IsMember(graph::grace_embedding_names()))
      ->capture_default_str();
  sub->add_option("--seed", o->training.seed, "random seed")->check(whole_number(0))->capture_default_str();
  sub->add_option("--threads", o->threads, "threads (0: the machine's; each step's two halves on two threads where there are two, the model the same either way)")
      ->check(whole_int(0))
      ->capture_default_str();
  return {sub, [o] {
            graph::GraceModel::check_folder(o->out, "--out");
            graph::set_torch_threads(o->threads);
            // Under mpirun the ranks train data-parallel (each its share of every batch) and rank 0 writes the model.
            const common::TrainingGroup group = launch_training_group();
            o->training.embedding = graph::grace_embedding_from_string(o->embedding);
            o->training.part_types = samples::dataset_catalog(o->data).type_names();
            const auto train = training_set(load_split(o->data, "train", true));
            const auto val = training_set(load_split(o->data, "val", true));
            spdlog::info("training on {} assemblies, validating on {}", train.size(), val.size());
            o->training.on_epoch = [](const graph::GraceEpochReport& r) {
              spdlog::info("epoch {:3d}: train loss {:.4f}, val step accuracy {:.4f}, {:.1f} s{}", r.epoch, r.train_loss,
                           r.val_step_accuracy, r.seconds, r.best ? " (best)" : "");
            };
            o->training.group = &group;
            const graph::GraceModel model = graph::GraceModel::train(train, val, o->training);
            if (group.rank() == 0) {
              model.save(o->out);
              spdlog::info("wrote {}", o->out);
            }
            return 0;
          }};
}

}  // namespace feasiflow::apps
