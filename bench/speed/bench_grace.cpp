// Benchmark: the GRACE encoder on a generated data set.
//  - training time per epoch and the validation step accuracy of the kept epoch;
//  - sequence precision and recall against the planner's sequences on the feasible test
//    assemblies (predicted with the model's threshold, 0.87): per assembly |P ∩ S| / |P| (over
//    assemblies with a prediction) and |P ∩ S| / |S|, averaged;
//  - embedding throughput, from assembly.json to embedding (geometry, graph, network).
// Usage: bench_grace [COUNT5 COUNT6 EPOCHS]   (defaults: 600 300 10; the paper's size is 6036 2865)
//        bench_grace --model GRACE_MODEL DATA   (a trained model on an existing data set: no training)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <set>
#include <string>

#include "graph/encoder/grace_model.h"
#include "samples/dataset/dataset_generation.h"
#include "samples/dataset/dataset_reading.h"

namespace {

using namespace feasiflow;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

std::vector<graph::GraceTrainingAssembly> feasible(const std::vector<samples::LoadedAssembly>& loaded) {
  std::vector<graph::GraceTrainingAssembly> out;
  for (const auto& a : loaded) out.push_back({a.row.id, a.graph, a.assembly.label->sequences});
  return out;
}

}  // namespace

graph::GraceModel train_model(const std::vector<graph::GraceTrainingAssembly>& train, const std::vector<graph::GraceTrainingAssembly>& val,
                              int epochs) {
  graph::GraceTrainingOptions training;
  training.epochs = epochs;
  std::vector<double> epoch_seconds;
  training.on_epoch = [&](const graph::GraceEpochReport& r) {
    epoch_seconds.push_back(r.seconds);
    std::printf("  epoch %d: train loss %.4f, val step accuracy %.4f, %.1f s\n", r.epoch, r.train_loss, r.val_step_accuracy, r.seconds);
    std::fflush(stdout);
  };
  graph::GraceModel model = graph::GraceModel::train(train, val, training);
  std::sort(epoch_seconds.begin(), epoch_seconds.end());
  std::printf("training: %.1f s per epoch (median of %zu), best val step accuracy %.4f\n", epoch_seconds[epoch_seconds.size() / 2],
              epoch_seconds.size(), model.step_accuracy(val));
  return model;
}

int main(int argc, char** argv) {
  graph::configure_process_for_torch();
  const bool trained = argc == 4 && std::string(argv[1]) == "--model";
  const int count5 = !trained && argc > 3 ? std::stoi(argv[1]) : 600, count6 = !trained && argc > 3 ? std::stoi(argv[2]) : 300;
  const int epochs = !trained && argc > 3 ? std::stoi(argv[3]) : 10;
  const std::filesystem::path folder =
      trained ? std::filesystem::path(argv[3]) : std::filesystem::temp_directory_path() / "feasiflow-bench-grace";
  if (!trained) {
    std::filesystem::remove_all(folder);
    samples::DatasetOptions options;
    options.counts = {count5, count6};
    samples::generate_dataset(options, folder);
  }

  const auto train = feasible(samples::load_assemblies(folder, "train", true));
  const auto val = feasible(samples::load_assemblies(folder, "val", true));
  const auto test = feasible(samples::load_assemblies(folder, "test", true));
  std::printf("data set %s: %zu train, %zu val, %zu test feasible assemblies\n", folder.c_str(), train.size(), val.size(), test.size());
  graph::GraceModel model;
  if (trained) {
    model = graph::GraceModel::load(argv[2]);
    std::printf("model %s: val step accuracy %.4f\n", argv[2], model.step_accuracy(val));
  } else {
    model = train_model(train, val, epochs);
  }

  double precision = 0, recall = 0;
  int with_prediction = 0;
  for (const auto& a : test) {
    const graph::SequencingResult r = model.sequence(a.graph);
    const std::set<std::vector<std::string>> valid(a.sequences.begin(), a.sequences.end());
    std::size_t hits = 0;
    for (const auto& s : r.sequences) hits += valid.count(s.parts);
    if (!r.sequences.empty()) {
      precision += static_cast<double>(hits) / static_cast<double>(r.sequences.size());
      ++with_prediction;
    }
    recall += static_cast<double>(hits) / static_cast<double>(valid.size());
  }
  std::printf("sequencing (threshold %.2f) on %zu feasible test assemblies: precision %.3f (%d with a prediction), recall %.3f\n",
              model.threshold(), test.size(), with_prediction ? precision / with_prediction : 0.0, with_prediction,
              recall / static_cast<double>(test.size()));

  const auto start = Clock::now();
  const auto everything = samples::load_assemblies(folder, "", false);
  std::vector<graph::GraceGraph> graphs;
  for (const auto& a : everything) graphs.push_back(a.graph);
  const double load_s = seconds_since(start);
  const auto embed_start = Clock::now();
  model.embed(graphs);
  const double embed_s = seconds_since(embed_start);
  std::printf("embedding %zu assemblies: %.0f per second from assembly.json (geometry and graph %.1f s, network %.1f s)\n",
              graphs.size(), static_cast<double>(graphs.size()) / (load_s + embed_s), load_s, embed_s);
  if (!trained) std::filesystem::remove_all(folder);
  return 0;
}
