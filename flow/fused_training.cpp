// Compiled like fused_flow.cpp: -O3, with -march=native -ffast-math unless FEASIFLOW_NATIVE is off.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "flow/fused_flow.h"
#include "flow/internal/fused_inverse_layer.h"
#include "flow/internal/fused_kernels.h"

namespace feasiflow::flow {

namespace {

using kernels::kLanes;

std::vector<std::vector<float>*> parameter_vectors(FusedFlowWeights& w) {
  std::vector<std::vector<float>*> out;
  for (FusedLayer& layer : w.layers) {
    if (layer.kind == FusedLayer::Kind::affine_coupling) {
      for (FusedLinear& l : layer.mlp) {
        out.push_back(&l.weight_t);
        out.push_back(&l.bias);
      }
    } else if (layer.kind == FusedLayer::Kind::act_norm) {
      out.push_back(&layer.loc);
      out.push_back(&layer.log_scale);
    }
  }
  return out;
}

FusedFlowWeights zeros_like(const FusedFlowWeights& w) {
  FusedFlowWeights z = w;
  for (std::vector<float>* p : parameter_vectors(z)) std::fill(p->begin(), p->end(), 0.0f);
  return z;
}

using Matrix = std::vector<float>;  // feature-major [rows][B]

// What the backward pass needs of one layer's forward (data → latent) pass.
struct LayerCache {
  Matrix passive, h1, h2, tanh_raw, inverse_scale, active_out;  // coupling
  Matrix out;                                                   // ActNorm
};

}  // namespace

struct FusedFlowTrainer::Chunk {
  int begin = 0, n = 0, B = 0;
  std::vector<LayerCache> caches;
  Matrix x, g, ld;  // the running sample matrix, its gradient, log-det per column
  FusedFlowWeights gradient;
  Matrix gp, gh1, gh2, scratch;
};

FusedFlowTrainer::FusedFlowTrainer(FusedFlowWeights weights, double learning_rate, double beta1, double beta2, double epsilon)
    : weights_(std::move(weights)), learning_rate_(learning_rate), beta1_(beta1), beta2_(beta2), epsilon_(epsilon) {
  first_moment_ = zeros_like(weights_);
  second_moment_ = zeros_like(weights_);
}

FusedFlowTrainer::~FusedFlowTrainer() = default;

double FusedFlowTrainer::compute_gradients(const float* x_rows, int n, const BaseTerm& base, int loss_rows) {
  const int d = weights_.dim;
  if (loss_rows <= 0) loss_rows = n;
  if (n == 0) {
    float none = 0.0f;
    base(&none, 0, loss_rows, &none, &none);
    if (chunks_.empty()) chunks_.push_back(std::make_unique<Chunk>());
    Chunk& k = *chunks_.front();
    if (k.gradient.layers.size() != weights_.layers.size()) k.gradient = zeros_like(weights_);
    for (std::vector<float>* g : parameter_vectors(k.gradient)) std::fill(g->begin(), g->end(), 0.0f);
    active_chunks_ = 1;
    return 0.0;
  }
  const float slope = weights_.negative_slope;
  // Two chunks (one per core) once each has a full lane block.
  const int n_chunks = n >= 2 * kLanes ? 2 : 1;
  while (static_cast<int>(chunks_.size()) < n_chunks) chunks_.push_back(std::make_unique<Chunk>());
  active_chunks_ = static_cast<std::size_t>(n_chunks);
  int widest = d;
  for (const FusedLayer& layer : weights_.layers) {
    for (const FusedLinear& l : layer.mlp) widest = std::max(widest, l.out);
  }

  tbb::parallel_for(0, n_chunks, [&](int c) {
    Chunk& k = *chunks_[static_cast<std::size_t>(c)];
    k.begin = n * c / n_chunks;
    k.n = n * (c + 1) / n_chunks - k.begin;
    k.B = (k.n + kLanes - 1) / kLanes * kLanes;
    const int B = k.B;
    const auto size = [B](int rows) { return static_cast<std::size_t>(rows) * B; };
    k.x.assign(size(d), 0.0f);
    k.ld.assign(B, 0.0f);
    for (int s = 0; s < k.n; ++s)
      for (int i = 0; i < d; ++i) k.x[size(i) + s] = x_rows[static_cast<std::size_t>(k.begin + s) * d + i];
    k.caches.resize(weights_.layers.size());
    Matrix p(size(widest));
    for (std::size_t li = weights_.layers.size(); li-- > 0;) {
      const FusedLayer& layer = weights_.layers[li];
      LayerCache& cache = k.caches[li];
      const int d1 = layer.passive, d2 = d - d1;
      if (layer.kind == FusedLayer::Kind::affine_coupling) {
        cache.passive.assign(k.x.begin(), k.x.begin() + static_cast<std::ptrdiff_t>(size(d1)));
        cache.h1.resize(size(layer.mlp[0].out));
        cache.h2.resize(size(layer.mlp[1].out));
        cache.inverse_scale.resize(size(d2));
      }
      kernels::inverse_layer(layer, d, B, k.x, k.ld.data(), p.data(), cache.inverse_scale.data(), [&](const float* passive, float* out) {
        kernels::linear(layer.mlp[0], passive, B, cache.h1.data());
        kernels::leaky_relu(cache.h1.data(), cache.h1.size(), slope);
        kernels::linear(layer.mlp[1], cache.h1.data(), B, cache.h2.data());
        kernels::leaky_relu(cache.h2.data(), cache.h2.size(), slope);
        kernels::linear(layer.mlp[2], cache.h2.data(), B, out);
      });
      if (layer.kind == FusedLayer::Kind::act_norm) cache.out = k.x;  // for its parameters' gradients
      if (layer.kind == FusedLayer::Kind::affine_coupling) {
        // The backward pass needs tanh(raw / c) = s / c (the clamp's derivative) and the output.
        const float c = layer.scale_clamp, inv_c = c > 0.0f ? 1.0f / c : 1.0f;
        cache.tanh_raw.assign(p.begin() + static_cast<std::ptrdiff_t>(size(d2)), p.begin() + static_cast<std::ptrdiff_t>(size(2 * d2)));
        for (float& t : cache.tanh_raw) t *= inv_c;
        cache.active_out.assign(k.x.begin() + static_cast<std::ptrdiff_t>(size(d1)), k.x.end());
      }
    }
  });

  // The base term over all rows at once.
  std::vector<float> z(static_cast<std::size_t>(n) * d), log_prob(static_cast<std::size_t>(n)), dloss_dz(z.size());
  for (int c = 0; c < n_chunks; ++c) {
    const Chunk& k = *chunks_[static_cast<std::size_t>(c)];
    for (int s = 0; s < k.n; ++s)
      for (int i = 0; i < d; ++i) z[static_cast<std::size_t>(k.begin + s) * d + i] = k.x[static_cast<std::size_t>(i) * k.B + s];
  }
  base(z.data(), n, loss_rows, log_prob.data(), dloss_dz.data());
  double loss = 0.0;
  for (int c = 0; c < n_chunks; ++c) {
    const Chunk& k = *chunks_[static_cast<std::size_t>(c)];
    for (int s = 0; s < k.n; ++s) loss -= static_cast<double>(log_prob[static_cast<std::size_t>(k.begin + s)]) + k.ld[s];
  }
  loss /= loss_rows;

  tbb::parallel_for(0, n_chunks, [&](int c) {
    Chunk& k = *chunks_[static_cast<std::size_t>(c)];
    const int B = k.B;
    const auto size = [B](int rows) { return static_cast<std::size_t>(rows) * B; };
    if (k.gradient.layers.size() != weights_.layers.size()) k.gradient = zeros_like(weights_);
    for (std::vector<float>* g : parameter_vectors(k.gradient)) std::fill(g->begin(), g->end(), 0.0f);
    k.g.assign(size(d), 0.0f);
    // ∂loss/∂log-det: −1/loss_rows per real sample, 0 for padding.
    std::vector<float> g_ld(B, 0.0f);
    for (int s = 0; s < k.n; ++s) {
      g_ld[s] = -1.0f / static_cast<float>(loss_rows);
      for (int i = 0; i < d; ++i) k.g[size(i) + s] = dloss_dz[static_cast<std::size_t>(k.begin + s) * d + i];
    }
    k.gp.resize(size(widest));
    k.gh1.resize(size(widest));
    k.gh2.resize(size(widest));
    k.scratch.resize(size(widest));
    for (std::size_t li = 0; li < weights_.layers.size(); ++li) {
      const FusedLayer& layer = weights_.layers[li];
      FusedLayer& grad = k.gradient.layers[li];
      const LayerCache& cache = k.caches[li];
      switch (layer.kind) {
        case FusedLayer::Kind::swap:
          std::rotate(k.g.begin(), k.g.begin() + static_cast<std::ptrdiff_t>(size(layer.passive)), k.g.end());
          break;
        case FusedLayer::Kind::act_norm:
          for (int i = 0; i < d; ++i) {
            const float inv = std::exp(-layer.log_scale[i]);
            float g_loc = 0.0f, g_log_scale = 0.0f;
            for (int b = 0; b < B; ++b) {
              const float gy = k.g[size(i) + b];
              g_loc -= gy * inv;
              g_log_scale -= gy * cache.out[size(i) + b] + g_ld[b];
              k.g[size(i) + b] = gy * inv;
            }
            grad.loc[i] += g_loc;
            grad.log_scale[i] += g_log_scale;
          }
          break;
        case FusedLayer::Kind::standardise:
          // Fixed: the gradient passes through to the input, nothing is trained.
          for (int i = 0; i < d; ++i) {
            const float inv = std::exp(-layer.log_scale[i]);
            for (int b = 0; b < B; ++b) k.g[size(i) + b] *= inv;
          }
          break;
        case FusedLayer::Kind::affine_coupling: {
          const int d1 = layer.passive, d2 = d - d1;
          const bool clamped = layer.scale_clamp > 0.0f;
          float* gp = k.gp.data();
          for (int i = 0; i < d2; ++i) {
            for (int b = 0; b < B; ++b) {
              const float gy2 = k.g[size(d1 + i) + b], e = cache.inverse_scale[size(i) + b];
              const float gs = -gy2 * cache.active_out[size(i) + b] - g_ld[b];
              const float t = cache.tanh_raw[size(i) + b];
              gp[size(i) + b] = -gy2 * e;                             // ∂/∂shift
              gp[size(d2 + i) + b] = clamped ? gs * (1.0f - t * t) : gs;  // ∂/∂raw log-scale
              k.g[size(d1 + i) + b] = gy2 * e;                         // ∂/∂active input
            }
          }
          float* scratch = k.scratch.data();
          kernels::linear_backward_weight(layer.mlp[2], cache.h2.data(), gp, B, grad.mlp[2].weight_t.data(), grad.mlp[2].bias.data(), scratch);
          kernels::linear_backward_input(layer.mlp[2], gp, B, k.gh2.data());
          for (std::size_t j = 0; j < cache.h2.size(); ++j) k.gh2[j] *= cache.h2[j] > 0.0f ? 1.0f : slope;
          kernels::linear_backward_weight(layer.mlp[1], cache.h1.data(), k.gh2.data(), B, grad.mlp[1].weight_t.data(), grad.mlp[1].bias.data(),
                                          scratch);
          kernels::linear_backward_input(layer.mlp[1], k.gh2.data(), B, k.gh1.data());
          for (std::size_t j = 0; j < cache.h1.size(); ++j) k.gh1[j] *= cache.h1[j] > 0.0f ? 1.0f : slope;
          kernels::linear_backward_weight(layer.mlp[0], cache.passive.data(), k.gh1.data(), B, grad.mlp[0].weight_t.data(),
                                          grad.mlp[0].bias.data(), scratch);
          kernels::linear_backward_input(layer.mlp[0], k.gh1.data(), B, k.gp.data());
          for (std::size_t j = 0; j < size(d1); ++j) k.g[j] += k.gp[j];  // the passive half also passes through
          break;
        }
      }
    }
  });
  return loss;
}

std::vector<std::vector<std::vector<float>*>> FusedFlowTrainer::kept_gradients() const {
  std::vector<std::vector<std::vector<float>*>> out;
  for (std::size_t c = 0; c < active_chunks_; ++c) out.push_back(parameter_vectors(chunks_[c]->gradient));
  return out;
}

FusedFlowWeights FusedFlowTrainer::gradients() const {
  FusedFlowWeights sum = zeros_like(weights_);
  const std::vector<std::vector<float>*> out = parameter_vectors(sum);
  for (const auto& in : kept_gradients()) {
    for (std::size_t p = 0; p < out.size(); ++p)
      for (std::size_t i = 0; i < out[p]->size(); ++i) (*out[p])[i] += (*in[p])[i];
  }
  return sum;
}

void FusedFlowTrainer::all_reduce_gradients(const std::function<void(float* values, std::size_t count)>& all_reduce) {
  const std::vector<std::vector<std::vector<float>*>> grads = kept_gradients();
  if (grads.empty()) return;
  std::size_t count = 0;
  for (const std::vector<float>* p : grads.front()) count += p->size();
  std::vector<float> flat(count, 0.0f);
  for (const auto& chunk_grads : grads) {
    std::size_t at = 0;
    for (const std::vector<float>* p : chunk_grads) {
      for (std::size_t i = 0; i < p->size(); ++i) flat[at + i] += (*p)[i];
      at += p->size();
    }
  }
  all_reduce(flat.data(), flat.size());
  // The sum goes to the first chunk; the others hold zeros, so that apply_adam's sum over chunks is it.
  std::size_t at = 0;
  for (std::vector<float>* p : grads.front()) {
    std::copy_n(flat.begin() + static_cast<std::ptrdiff_t>(at), p->size(), p->begin());
    at += p->size();
  }
  for (std::size_t c = 1; c < grads.size(); ++c) {
    for (std::vector<float>* p : grads[c]) std::fill(p->begin(), p->end(), 0.0f);
  }
}

bool FusedFlowTrainer::gradients_are_finite() const {
  // An exponent test on the bits, not std::isfinite: -ffast-math lets the compiler assume that
  // no value is infinite or NaN and drop such checks.
  constexpr std::uint32_t kExponent = 0x7f800000u;
  std::atomic<bool> finite{true};
  for (const auto& grads : kept_gradients()) {
    tbb::parallel_for(std::size_t{0}, grads.size(), [&](std::size_t p) {
      std::uint32_t non_finite = 0;
      for (const float g : *grads[p]) {
        std::uint32_t bits;
        std::memcpy(&bits, &g, sizeof bits);
        non_finite |= static_cast<std::uint32_t>((bits & kExponent) == kExponent);
      }
      if (non_finite) finite.store(false, std::memory_order_relaxed);
    });
  }
  return finite.load();
}

void FusedFlowTrainer::apply_adam() {
  ++step_;
  const double bias1 = 1.0 - std::pow(beta1_, static_cast<double>(step_)), bias2 = 1.0 - std::pow(beta2_, static_cast<double>(step_));
  const float step_size = static_cast<float>(learning_rate_ / bias1), root_bias2 = static_cast<float>(std::sqrt(bias2));
  const float b1 = static_cast<float>(beta1_), b2 = static_cast<float>(beta2_), eps = static_cast<float>(epsilon_);
  const std::vector<std::vector<float>*> params = parameter_vectors(weights_), m = parameter_vectors(first_moment_),
                                         v = parameter_vectors(second_moment_);
  const std::vector<std::vector<std::vector<float>*>> grads = kept_gradients();
  tbb::parallel_for(std::size_t{0}, params.size(), [&](std::size_t p) {
    float* w = params[p]->data();
    float* mp = m[p]->data();
    float* vp = v[p]->data();
    for (std::size_t i = 0; i < params[p]->size(); ++i) {
      float g = 0.0f;
      for (const auto& gc : grads) g += (*gc[p])[i];
      mp[i] = b1 * mp[i] + (1.0f - b1) * g;
      vp[i] = b2 * vp[i] + (1.0f - b2) * g * g;
      w[i] -= step_size * mp[i] / (std::sqrt(vp[i]) / root_bias2 + eps);
    }
  });
}

}  // namespace feasiflow::flow
