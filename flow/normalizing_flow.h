// Normalizing flows over vectors (LibTorch), in the style of normflows: each layer is a small
// module whose forward (latent → data direction) and inverse (data → latent) both return the
// log-determinant of their Jacobian; a flow composes layers in a list over a base distribution.
//   log q(x) = log p(z) + Σ_layers log|det ∂(layer inverse)/∂(its input)|,  z = f⁻¹(x).
// flow/ knows nothing of assemblies: it models vectors of dimension d.
#pragma once

#include <torch/torch.h>

#include <memory>
#include <utility>
#include <vector>

#include "flow/fused_flow.h"

namespace feasiflow::flow {

// (output, log|det J|) with log_det of shape [batch].
using FlowResult = std::pair<torch::Tensor, torch::Tensor>;

struct FlowLayerImpl : torch::nn::Module {
  virtual FlowResult forward(const torch::Tensor& z) = 0;  // latent side → data side
  virtual FlowResult inverse(const torch::Tensor& x) = 0;  // data side → latent side
};
TORCH_MODULE(FlowLayer);

// Real-NVP affine coupling: the first d1 = ⌊d/2⌋ coordinates pass through and parameterise an
// affine map of the other d2 = d − d1 coordinates: x2 = z2 · exp(s(z1)) + t(z1). The parameter map
// is an MLP d1 → hidden → hidden → 2·d2 (LeakyReLU), shift and scale interleaved in its output,
// last layer zero-initialised (so a new block is the identity); scale map exp of a soft-clamped
// log-scale s = c·tanh(raw / c). Without the clamp (c = 0: plain exp) a trained flow's scales
// compound over the layers in low-density regions until single and even double precision
// overflow — exactly where out-of-distribution designs land (docs/decisions/coupling-scale-clamp.md).
struct AffineCouplingImpl : FlowLayerImpl {
  AffineCouplingImpl(int64_t dim, int64_t hidden, double scale_clamp = 5.0);
  FlowResult forward(const torch::Tensor& z) override;
  FlowResult inverse(const torch::Tensor& x) override;
  std::pair<torch::Tensor, torch::Tensor> shift_and_log_scale(const torch::Tensor& passive);

  int64_t d1, d2;
  double scale_clamp;
  torch::nn::Sequential mlp{nullptr};
};
TORCH_MODULE(AffineCoupling);

// Swap permutation: (a, b) → (b, a) with a the first ⌊d/2⌋ coordinates; log-det 0.
struct SwapImpl : FlowLayerImpl {
  explicit SwapImpl(int64_t dim);
  FlowResult forward(const torch::Tensor& z) override;
  FlowResult inverse(const torch::Tensor& x) override;
  int64_t d1;
};
TORCH_MODULE(Swap);

// ActNorm: x = z · exp(log_scale) + loc per coordinate. Data-initialised: the first inverse call
// in training mode sets loc and log_scale so that its output has zero mean and unit variance.
struct ActNormImpl : FlowLayerImpl {
  explicit ActNormImpl(int64_t dim);
  FlowResult forward(const torch::Tensor& z) override;
  FlowResult inverse(const torch::Tensor& x) override;
  torch::Tensor loc, log_scale, initialised;
};
TORCH_MODULE(ActNorm);

// Standardise: a fixed affine layer, x = z · std + mean per coordinate, inverse (x − mean) / std
// with log-determinant −Σ log std; nothing is trained. As a flow's last layer (the first one the
// data meets) it gives the couplings unit-scale inputs, while log q stays a density of the input
// in its own units: embeddings whose coordinates differ in scale by orders of magnitude otherwise
// make a deep stack's first steps overflow. mean and std are constants of the model (its config
// stores them), so the layer holds no parameters or buffers.
struct StandardiseImpl : FlowLayerImpl {
  StandardiseImpl(torch::Tensor mean, torch::Tensor std);
  FlowResult forward(const torch::Tensor& z) override;
  FlowResult inverse(const torch::Tensor& x) override;
  torch::Tensor mean, std;  // [d], std > 0
};
TORCH_MODULE(Standardise);

// Base distributions: log-density and sampling.
struct BaseDistributionImpl : torch::nn::Module {
  virtual torch::Tensor log_prob(const torch::Tensor& z) = 0;  // [batch]
  virtual torch::Tensor sample(int64_t n) = 0;                  // [n, d]
};
TORCH_MODULE(BaseDistribution);

// Diagonal Gaussian with trainable mean and log standard deviation (starts standard normal).
struct DiagonalGaussianImpl : BaseDistributionImpl {
  explicit DiagonalGaussianImpl(int64_t dim, bool trainable = true);
  torch::Tensor log_prob(const torch::Tensor& z) override;
  torch::Tensor sample(int64_t n) override;
  torch::Tensor loc, log_scale;
};
TORCH_MODULE(DiagonalGaussian);

// Resampled Gaussian (Stimper et al., 2022): a standard Gaussian π reshaped by a learned acceptance
// a(z) = sigmoid(MLP d → d/2 → d/2 → 1) through rejection sampling truncated after T proposals:
//   p(z) = π(z) · ((1 − α) · a(z) / Z + α),  Z = E_π[a],  α = (1 − Z)^(T−1),
// which integrates to one. During training Z is a running estimate, updated with momentum ε from
// fresh proposals each call; estimate_normaliser() fixes it from many proposals for evaluation.
struct ResampledGaussianImpl : BaseDistributionImpl {
  explicit ResampledGaussianImpl(int64_t dim, int64_t truncation = 100, double momentum = 0.1, int64_t proposals = 256);
  torch::Tensor log_prob(const torch::Tensor& z) override;
  torch::Tensor sample(int64_t n) override;
  torch::Tensor acceptance(const torch::Tensor& z);
  void estimate_normaliser(int64_t n_proposals);

  int64_t dim, truncation, proposals;
  double momentum;
  torch::nn::Sequential acceptance_net{nullptr};
  torch::Tensor normaliser;  // buffer Z, −1 until first estimated
};
TORCH_MODULE(ResampledGaussian);

struct LogLikelihood {
  torch::Tensor log_q;        // [batch] log q(x)
  torch::Tensor base;         // [batch] log p(z)
  torch::Tensor log_det;      // [batch] Σ log|det| of the layers' inverses
  torch::Tensor latent;       // [batch, d] z = f⁻¹(x)
};

// The composed flow: layers applied to a base sample in order (latent → data); their inverses in
// reverse order take data to the latent space. Layers with parameters or buffers are registered as
// submodules "layer<i>" (i: the position in the list); layers without any (swaps, the fixed
// standardisation) have nothing to save and are not.
struct NormalizingFlowImpl : torch::nn::Module {
  NormalizingFlowImpl(std::vector<FlowLayer> layers, BaseDistribution base);
  LogLikelihood log_likelihood(const torch::Tensor& x);
  FlowResult inverse(const torch::Tensor& x);   // (z, Σ log-det)
  FlowResult forward(const torch::Tensor& z);   // (x, Σ log-det)
  torch::Tensor sample(int64_t n);

  std::vector<FlowLayer> layers;
  BaseDistribution base{nullptr};
};
TORCH_MODULE(NormalizingFlow);

// The paper's Real-NVP: n_blocks × (affine coupling, swap), optionally with ActNorm before each
// coupling, over base (a trainable diagonal Gaussian when null), and, when input_standardisation
// is given, a last Standardise layer.
NormalizingFlow make_real_nvp(int64_t dim, int64_t n_blocks, int64_t hidden, bool act_norm = false,
                              double scale_clamp = 5.0, BaseDistribution base = nullptr,
                              Standardise input_standardisation = nullptr);

// A concrete layer or base held through its abstract interface (ModuleHolder's forwarding
// constructor would otherwise try to build the interface itself).
template <typename Holder, typename Module>
Holder as(const Module& module) {
  return Holder(std::static_pointer_cast<typename Holder::ContainedType>(module.ptr()));
}

// The flow's weights in the fused layout (fused_flow.h), and back: unfuse_layers writes the
// layers' parameters (couplings, ActNorm) of weights into flow, whose structure must match.
FusedFlowWeights fuse(const NormalizingFlow& flow);
void unfuse_layers(const FusedFlowWeights& weights, NormalizingFlow& flow);

}  // namespace feasiflow::flow
