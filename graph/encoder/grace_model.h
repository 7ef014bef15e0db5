// GraceModel: the trained GRACE network with its feature normalisation, behind a header free of
// LibTorch. It trains on the states of feasible sequences (which parts may come next), predicts
// next-part probabilities, sequences assemblies by walking confident next parts (the paper's
// "GRACE, feasible-only" baseline) and embeds assemblies (embedding_dim() values each — 94, 188
// with the spread, 376 with the extremes — the flow's input; what they are made of is the model's
// GraceEmbedding).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "graph/encoder/grace_embedding.h"
#include "graph/grace_features.h"

namespace feasiflow::common {
class TrainingGroup;  // common/distributed/training_group.h
}  // namespace feasiflow::common

namespace feasiflow::graph {

// A feasible assembly for training: its graph and its valid sequences (part ids).
struct GraceTrainingAssembly {
  std::string id;
  GraceGraph graph;
  std::vector<std::vector<std::string>> sequences;
};

struct GraceEpochReport {
  int epoch = 0;
  double train_loss = 0.0;
  double val_step_accuracy = 0.0;  // states whose most probable unplaced part is a valid next part
  double seconds = 0.0;
  bool best = false;
};

struct GraceTrainingOptions {
  int hidden = 94;
  int surface_layers = 3;
  double negative_slope = 0.15;
  // Edge features in the surface layers' messages too (grace_network.h); off is the reference
  // network. On by default: it raised the flow's validation AUROC (docs/results/grace.md,
  // docs/decisions/reference-grace-network.md).
  bool edge_messages = true;
  // What embed() returns (grace_embedding.h); stored with the model, and train-flow may choose
  // another for the flow's copy of the encoder.
  GraceEmbedding embedding = GraceEmbedding::surface_messages;
  int epochs = 100;
  int patience = 10;              // early stopping on validation step accuracy
  int batch_size = 256;           // states per step
  double learning_rate = 2e-3;    // Adam
  double placed_penalty = 0.3;    // δ: loss = (1 − δ)·BCE + δ·mean probability of placed parts
  std::uint64_t seed = 1;
  double threshold = 0.87;        // stored with the model for sequencing
  // The catalog's type names, the encoder's one-hot type columns in this order; empty: the types
  // of the training designs, sorted.
  std::vector<std::string> part_types;
  std::function<void(const GraceEpochReport&)> on_epoch;
  // Data-parallel training: every process of the group passes the same data and options, each
  // computes its share of every batch and of the validation, and all end with the same model
  // (equal to one process's up to the order of floating-point sums). Nothing: one process.
  const common::TrainingGroup* group = nullptr;
};

// ∂(objective)/∂(raw input features) of one graph, shaped like GraceGraph's matrices (units: per
// unit of each feature, e.g. per mm). Edge flag columns hold the formal derivative.
struct GraceFeatureGradient {
  Eigen::MatrixXd surface;  // #S × surface features
  Eigen::MatrixXd part;     // #P × part features
  Eigen::MatrixXd edge;     // #E × edge features (directed edges, as in GraceGraph)
};

struct SequencePrediction {
  std::vector<std::string> parts;
  std::vector<double> step_probabilities;
  double probability = 1.0;  // product of the step probabilities
};

struct SequencingResult {
  std::vector<SequencePrediction> sequences;  // complete sequences, most probable first
  double feasibility_score = 0.0;             // smallest step probability of the most probable one; 0 if none
};

// Call once at program start, before any tensor work. LibTorch allocates and frees large tensors
// at every step; glibc would hand them back to the system each time (page faults), which doubles
// training time: freed memory is kept for reuse, in one arena for every thread. LibTorch runs its own threads; OpenBLAS's
// threads would spin against them (half the CPU time in sched_yield): OpenBLAS gets one thread
// unless OPENBLAS_NUM_THREADS says otherwise.
void configure_process_for_torch();

// LibTorch's intra-op threads for the whole process (0: leave its default, which on a machine of
// two hyperthreads is one). The program sets it once (the CLI's --threads); GRACE training runs
// its two chunks on one intra-op thread each while it trains and restores the count.
void set_torch_threads(int threads);

// Designs embedded per forward pass by GraceModel::embed. The edge tensors (edges × hidden floats)
// of a few dozen designs stay within the caches; hundreds at once are hundreds of MB per tensor,
// paged in afresh per op. A design's embedding can differ in its last bits with the designs that
// share its pass (the BLAS kernels' blocking): work split into blocks of multiples of this (the
// ranks of an mpirun launch) gives the numbers of one process.
constexpr std::size_t kEmbeddingBatchDesigns = 16;

class GraceModel {
 public:
  GraceModel();
  ~GraceModel();
  GraceModel(GraceModel&&) noexcept;
  GraceModel& operator=(GraceModel&&) noexcept;

  // Trains on the states of the train assemblies' sequences; keeps the epoch with the best
  // validation step accuracy (val: feasible assemblies too). Throws InputError when train is empty.
  static GraceModel train(const std::vector<GraceTrainingAssembly>& train, const std::vector<GraceTrainingAssembly>& val,
                          const GraceTrainingOptions& options);

  // Folder: model.json (config, feature names, normalisation, threshold, training figures,
  // versions) and grace.pt (weights). load() checks model.json against this code's features and
  // sizes and throws InputError naming the file and field on any mismatch. Written whole or not at
  // all (common::StagedFolder): an earlier model there is replaced, a folder of other files refused.
  void save(const std::filesystem::path& folder) const;
  // Throws what save(folder) would for the folder, naming field: checked before a training.
  static void check_folder(const std::filesystem::path& folder, const std::string& field);
  static GraceModel load(const std::filesystem::path& folder);

  // Probability that each part can be assembled next, for each state (placed flags per part).
  std::vector<std::vector<double>> next_part_probabilities(const GraceGraph& graph,
                                                           const std::vector<std::vector<bool>>& states) const;
  // Fraction of the states of the assemblies' sequences whose most probable unplaced part is valid.
  double step_accuracy(const std::vector<GraceTrainingAssembly>& assemblies) const;
  // Walks the tree of next parts whose probability exceeds threshold (model default when < 0).
  SequencingResult sequence(const GraceGraph& graph, double threshold = -1.0, std::size_t max_sequences = 1000) const;
  // The embedding() of each unplaced graph: graphs.size() × embedding_dim(), kEmbeddingBatchDesigns graphs
  // per forward pass.
  Eigen::MatrixXd embed(const std::vector<GraceGraph>& graphs) const;
  // The vector-Jacobian product of the embedding: ∂(weight · embed(graph))/∂(raw features), by
  // autograd through the network and the feature normalisation. weight: embedding_dim() values.
  GraceFeatureGradient embedding_gradient(const GraceGraph& graph, const Eigen::VectorXd& weight) const;
  // Values per embedding: hidden, 2 · hidden for surface_messages_spread, 4 · hidden for
  // surface_messages_extremes.
  int embedding_dim() const;
  // The catalog type names the encoder was trained with (its one-hot type columns).
  const std::vector<std::string>& part_types() const;
  // What embed() and embedding_gradient() compute. Models saved before the choice existed
  // load as part_mean, the only embedding they had.
  GraceEmbedding embedding() const;
  void set_embedding(GraceEmbedding embedding);
  double threshold() const;
  const FeatureNormalisation& normalisation() const;
  // Whether this model was trained with options' settings: the same network, part types (when
  // options names them), seed, epochs, patience, batch size, learning rate, penalty and threshold,
  // on train_assemblies designs (the training record of model.json; one saved before its epochs
  // were recorded passes when it ran options.epochs epochs). Which designs is the caller's to
  // vouch for (the Table 1 experiment's data/ refuses other options); the embedding is not
  // compared (it changes no weight: set_embedding). A run that stops may so keep its trainings.
  bool trained_as(const GraceTrainingOptions& options, std::size_t train_assemblies) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace feasiflow::graph
