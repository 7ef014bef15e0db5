// FlowModel: a trained Real-NVP flow over d-dimensional vectors behind a header free of LibTorch:
// training by maximum likelihood (Adam, early stopping on a validation score), log q with its two
// terms through a fused CPU path, gradients of log q with respect to the input, sampling, and a
// model folder that reloads to identical outputs. It models vectors; what they mean is the
// caller's business.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "flow/fused_flow.h"

namespace feasiflow::common {
class TrainingGroup;  // common/distributed/training_group.h
}  // namespace feasiflow::common

namespace feasiflow::flow {

// The base distribution: a trainable diagonal Gaussian, or the resampled Gaussian of Stimper et
// al. (2022).
enum class FlowBase { gaussian, resampled };
std::string to_string(FlowBase base);  // "gaussian", "resampled"
// Throws std::invalid_argument for any other name.
FlowBase flow_base_from_string(const std::string& name);

struct FlowConfig {
  int dim = 94;
  int blocks = 109;              // coupling blocks, each followed by a swap
  int hidden = 94;               // coupling MLP: d/2 → hidden → hidden → d
  FlowBase base = FlowBase::gaussian;
  bool act_norm = false;         // ActNorm before each coupling
  double scale_clamp = 5.0;      // soft clamp of the log-scales (see AffineCoupling)
  // A fixed affine map in front of the couplings, x ↦ (x − mean) / std with the training set's
  // per-coordinate mean and standard deviation, and its log-determinant −Σ log std in log q.
  // Embeddings whose coordinates differ in scale by orders of magnitude make a deep stack's first
  // steps overflow; standardised, every flow starts from unit-scale inputs.
  bool standardise_input = true;
  int truncation = 100;          // resampled base: T
  double momentum = 0.1;         // resampled base: ε of the running normaliser estimate
};

struct FlowEpochReport {
  int epoch = 0;
  double train_nll = 0.0;          // mean −log q over the epoch's batches (nats)
  double train_bits_per_dim = 0.0; // train_nll · log2(e) / d
  double val_score = 0.0;          // the validation score (higher is better)
  int skipped_steps = 0;           // steps whose loss was not finite (no update made)
  double seconds = 0.0;            // the epoch, validation and checkpoint included
  double step_seconds = 0.0;       // mean time of one training step
  bool best = false;
};

struct FlowTrainingOptions {
  int epochs = 200;
  int patience = 10;          // early stopping: epochs without a better validation score
  int batch_size = 32;
  double learning_rate = 1e-5;
  std::uint64_t seed = 1;
  // The layers' gradients by the fused path (FusedFlowTrainer: hand-written backward, Adam on the
  // fused weights); false: LibTorch's autograd and optimiser for everything. The base
  // distribution is trained by LibTorch either way.
  bool fused_training = true;
  // Gaussian noise added to each training batch, as a fraction of each coordinate's standard
  // deviation over the training set (0: none); a regulariser against a density collapsing onto
  // the training points.
  double input_noise = 0.0;
  // Validation score of the validation vectors' log q (e.g. AUROC against their labels; higher
  // is better). Unset: the mean validation log-likelihood.
  std::function<double(const Eigen::VectorXd& val_log_q)> validation_score;
  std::function<void(const FlowEpochReport&)> on_epoch;
  // Data-parallel training: every process of the group passes the same data and options, each
  // computes the loss and gradients of its share of every batch, and the summed gradients make
  // every process take the same steps (the same model on all). Null: this process alone.
  const common::TrainingGroup* group = nullptr;
};

struct FlowScores {
  Eigen::VectorXd log_q;    // [n] log q(x)
  Eigen::VectorXd base;     // [n] log p(z), the base distribution's term
  Eigen::VectorXd log_det;  // [n] log|det ∂f⁻¹/∂x|
  Eigen::MatrixXd latent;   // [n, d] z = f⁻¹(x)
};

class FlowModel {
 public:
  FlowModel();
  ~FlowModel();
  FlowModel(FlowModel&&) noexcept;
  FlowModel& operator=(FlowModel&&) noexcept;

  // A new, untrained flow (couplings start as the identity) with weights drawn from seed.
  static FlowModel create(const FlowConfig& config, std::uint64_t seed);

  // Maximum-likelihood training on the rows of train ([n, d]); after each epoch the validation
  // rows are scored and the epoch with the best validation score is kept. A step whose loss is not
  // finite makes no update and is counted in the epoch report; an epoch with no finite step
  // throws std::runtime_error. Throws std::invalid_argument on an empty or mis-sized input.
  static FlowModel train(const Eigen::MatrixXd& train, const Eigen::MatrixXd& val, const FlowConfig& config,
                         const FlowTrainingOptions& options);

  // log q and its terms for the rows of x ([n, d]), through the fused inference path (Eigen over
  // the same weights, float32 as trained, the standardisation included). Rows are scored in
  // parallel.
  FlowScores score(const Eigen::MatrixXd& x) const;
  // How score() keeps the coupling weights (float32 unless set; the model's files are unchanged).
  // The 16-bit forms halve the bytes that a single design's log q streams; they change log q in
  // its last digits (docs/results/flow-speed.md). Throws std::invalid_argument when a weight does
  // not fit the form (float16: |w| ≥ 65520, which rounds to infinity).
  void set_inference_precision(WeightPrecision precision);
  WeightPrecision inference_precision() const;
  // The same through LibTorch's modules, for checking the fused path.
  FlowScores score_with_torch(const Eigen::MatrixXd& x) const;
  // ∂log q/∂x for each row ([n, d]), by LibTorch's autograd.
  Eigen::MatrixXd log_q_gradient(const Eigen::MatrixXd& x) const;
  // n samples from the flow ([n, d]); seeded.
  Eigen::MatrixXd sample(int n, std::uint64_t seed) const;

  // Folder: flow.json (config, training figures, caller's metadata, versions) and flow.pt
  // (weights). load() checks the config and throws InputError naming the file and field.
  void save(const std::filesystem::path& folder) const;
  static FlowModel load(const std::filesystem::path& folder);

  const FlowConfig& config() const;
  std::int64_t parameter_count() const;
  // Training figures (epochs, best epoch, per-epoch reports), and free metadata kept with the model.
  const nlohmann::json& training() const;
  nlohmann::json& metadata();
  const nlohmann::json& metadata() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace feasiflow::flow
