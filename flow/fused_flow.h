// The fused inference path of a Real-NVP flow: log q(x), its two terms and z = f⁻¹(x) in plain
// float32 loops over the trained weights, with no per-operation dispatch. LibTorch spends most
// of a single-sample evaluation of a deep flow in per-op overhead (about 15 ops per layer); here
// a layer is three small matrix products and one pass over the coordinates. Numerically the same
// as the modules in normalizing_flow.h (float32 rounding aside).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace feasiflow::flow {

// A linear map y = W x + b, W stored transposed: weight_t row-major [in, out].
struct FusedLinear {
  int in = 0, out = 0;
  std::vector<float> weight_t, bias;
};

struct FusedLayer {
  enum class Kind { affine_coupling, swap, act_norm, standardise } kind = Kind::swap;
  int passive = 0;  // affine_coupling and swap: d1 = ⌊d/2⌋, the coordinates that pass through
  // affine_coupling: MLP passive (d1) → hidden → hidden → 2·d2, LeakyReLU between, the last
  // layer's rows reordered so that rows [0, d2) are the shift and [d2, 2·d2) the raw log-scale.
  FusedLinear mlp[3];
  float scale_clamp = 0.0f;  // log-scale = c · tanh(raw / c); 0: raw
  // act_norm and standardise (fixed, never trained): x = z · exp(log_scale) + loc per coordinate
  std::vector<float> loc, log_scale;
};

struct FusedFlowWeights {
  int dim = 0;
  float negative_slope = 0.01f;      // LeakyReLU
  std::vector<FusedLayer> layers;    // in the flow's order (latent → data)
  enum class Base { gaussian, resampled } base = Base::gaussian;
  std::vector<float> base_loc, base_log_scale;  // gaussian
  FusedLinear acceptance[3];                    // resampled: d → h → h → 1, sigmoid
  double normaliser = 1.0;                      // resampled: Z
  int truncation = 100;                         // resampled: T
};

// How the fused inference path keeps the coupling MLPs' weights: float32 as trained, or a 16-bit
// form widened to float32 as each weight is read (every sum and everything else stays float32).
// A deep flow's single-sample log q reads every weight once, so its time is bound by the bytes it
// streams: 16-bit weights halve them (docs/results/flow-speed.md has the time and the error).
enum class WeightPrecision { float32, bfloat16, float16 };

class FusedFlow {
 public:
  // Throws std::invalid_argument for a float16 flow with a weight outside float16's range.
  explicit FusedFlow(FusedFlowWeights weights, WeightPrecision precision = WeightPrecision::float32);

  // For n samples x (row-major [n, dim]): log q, base term and log-det ([n] each) and, when
  // latent is not null, z (row-major [n, dim]). Rows are split over threads in blocks.
  void log_likelihood(const float* x, std::int64_t n, float* log_q, float* base, float* log_det, float* latent) const;

  int dim() const { return weights_.dim; }
  WeightPrecision precision() const { return precision_; }

 private:
  void block(const float* x, int n, float* log_q, float* base, float* log_det, float* latent) const;
  // The coupling MLP of layer index on the feature-major batch x ([d][B]) into p, through h1, h2.
  template <class Format>
  void coupling_mlp(std::size_t index, const float* x, int B, float* h1, float* h2, float* p) const;
  FusedFlowWeights weights_;  // the coupling MLPs' weights moved into packed_ and compact_
  WeightPrecision precision_;
  int max_width_ = 0;  // widest layer, for the scratch buffers
  // The coupling MLPs' weights in one buffer, in the order block() reads them (the inverse runs
  // the layers last to first). A deep flow streams tens of MB of weights per sample; one
  // ascending stream keeps the hardware prefetcher ahead, where separately allocated matrices
  // restart it at each one (docs/results/flow-speed.md).
  struct PackedLinear {
    int in = 0, out = 0;
    std::size_t weight_t = 0, bias = 0;  // offsets into compact_ (compact weights) or packed_
  };
  std::vector<float> packed_;           // float32: weights and biases; compact: the biases
  std::vector<std::uint16_t> compact_;  // compact: the weights (bf16 or fp16 bits)
  std::vector<std::array<PackedLinear, 3>> packed_mlp_;  // one per layer of weights_.layers
};

// Maximum-likelihood training of the layers on the fused weights: a forward pass that keeps the
// activations, a hand-written backward pass, and PyTorch's Adam, with the batch split over
// threads. LibTorch's autograd spends most of a deep flow's training step in per-operation
// overhead; this does the same arithmetic in a few loops per layer. The base distribution stays
// with the caller (BaseTerm), so any base works; ActNorm layers must already be initialised.
class FusedFlowTrainer {
 public:
  // For latent rows z (row-major [n, dim]): each row's base log-density into log_prob, and
  // ∂loss/∂z (row-major) of loss = −(sum over the n rows of log q) / loss_rows into dloss_dz. The
  // caller keeps (and steps) the gradients of the base's own parameters. n may be 0 (an empty share
  // of a data-parallel batch): a base that draws random numbers must draw them all the same.
  using BaseTerm = std::function<void(const float* z, int n, int loss_rows, float* log_prob, float* dloss_dz)>;

  FusedFlowTrainer(FusedFlowWeights weights, double learning_rate, double beta1 = 0.9, double beta2 = 0.999, double epsilon = 1e-8);
  ~FusedFlowTrainer();

  // Loss −(sum of log q over the rows of x) / loss_rows (x: [n, dim] row-major; loss_rows 0: n,
  // the mean) and its gradients, kept for apply_adam(). In data-parallel training each process
  // passes its share of a batch of loss_rows rows (possibly none), so that the processes' summed
  // losses and gradients are those of the whole batch. The loss is returned as computed; the
  // caller checks that it is finite.
  double compute_gradients(const float* x, int n, const BaseTerm& base, int loss_rows = 0);
  // Replaces the kept gradients by their sum over the processes of a data-parallel group:
  // all_reduce gets them as one buffer of count floats and sums it in place, on every process.
  void all_reduce_gradients(const std::function<void(float* values, std::size_t count)>& all_reduce);
  // Whether every kept gradient is finite: a finite loss can still overflow in the backward pass,
  // and one Adam step with a non-finite gradient ruins every weight it touches.
  bool gradients_are_finite() const;
  // One Adam step with the kept gradients (as torch.optim.Adam, no weight decay).
  void apply_adam();

  const FusedFlowWeights& weights() const { return weights_; }
  // The kept gradients ∂loss/∂(layer parameters), in the weights' layout.
  FusedFlowWeights gradients() const;

 private:
  struct Chunk;
  // The parameter vectors of each chunk's gradient of the last compute_gradients() (its chunks
  // only: a smaller batch than the one before uses fewer).
  std::vector<std::vector<std::vector<float>*>> kept_gradients() const;
  FusedFlowWeights weights_, first_moment_, second_moment_;
  std::vector<std::unique_ptr<Chunk>> chunks_;
  std::size_t active_chunks_ = 0;  // the chunks of the last compute_gradients()
  double learning_rate_, beta1_, beta2_, epsilon_;
  long step_ = 0;
};

}  // namespace feasiflow::flow
