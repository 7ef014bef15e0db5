// One layer of a fused flow's inverse pass (data → latent), shared by the scorer (FusedFlow) and
// the trainer (FusedFlowTrainer), both compiled -O3 (with -march=native -ffast-math unless
// FEASIFLOW_NATIVE is off).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "flow/fused_flow.h"

namespace feasiflow::flow::kernels {

// Applies the inverse of layer to x, the feature-major sample matrix ([d][B]: row i holds
// coordinate i of B samples), and subtracts the layer's log|det| of each sample from ld ([B]).
// For a coupling, coupling_mlp(passive, p) writes the coupling network's output for the passive
// rows ([d1][B], the first of x) into p ([2 d2][B]: the shift, then the raw log-scale); on return
// p's second half holds the clamped log-scale s = c·tanh(raw / c) (raw without a clamp), and
// inverse_scale, unless null, exp(−s) ([d2][B]) — what a backward pass needs.
template <class CouplingMlp>
void inverse_layer(const FusedLayer& layer, int d, int B, std::vector<float>& x, float* ld, float* p, float* inverse_scale,
                   CouplingMlp&& coupling_mlp) {
  const auto rows = [B](int r) { return static_cast<std::size_t>(r) * static_cast<std::size_t>(B); };
  switch (layer.kind) {
    case FusedLayer::Kind::swap:
      // Inverse of (a, b) → (b, a) with |a| = d1: the last d1 rows move to the front.
      std::rotate(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(rows(d - layer.passive)), x.end());
      break;
    case FusedLayer::Kind::act_norm:
    case FusedLayer::Kind::standardise:
      for (int i = 0; i < d; ++i) {
        const float loc = layer.loc[i], inv = std::exp(-layer.log_scale[i]);
        float* row = x.data() + rows(i);
        for (int b = 0; b < B; ++b) row[b] = (row[b] - loc) * inv;
        for (int b = 0; b < B; ++b) ld[b] -= layer.log_scale[i];
      }
      break;
    case FusedLayer::Kind::affine_coupling: {
      const int d1 = layer.passive, d2 = d - d1;
      coupling_mlp(static_cast<const float*>(x.data()), p);
      // Rows i of shift, log-scale and the active half are contiguous over (i, b): one flat loop
      // each, so that even a single sample vectorises (exp included).
      const float c = layer.scale_clamp, inv_c = c > 0.0f ? 1.0f / c : 0.0f;
      const std::size_t count = rows(d2);
      const float* shift = p;
      float* s = p + count;
      float* active = x.data() + rows(d1);
      if (c > 0.0f) {
        for (std::size_t j = 0; j < count; ++j) s[j] = c * std::tanh(s[j] * inv_c);
      }
      if (inverse_scale) {
        for (std::size_t j = 0; j < count; ++j) {
          inverse_scale[j] = std::exp(-s[j]);
          active[j] = (active[j] - shift[j]) * inverse_scale[j];
        }
      } else {
        for (std::size_t j = 0; j < count; ++j) active[j] = (active[j] - shift[j]) * std::exp(-s[j]);
      }
      if (B == 1) {
        float sum = 0.0f;
        for (std::size_t j = 0; j < count; ++j) sum += s[j];
        ld[0] -= sum;
      } else {
        for (int i = 0; i < d2; ++i)
          for (int b = 0; b < B; ++b) ld[b] -= s[rows(i) + static_cast<std::size_t>(b)];
      }
      break;
    }
  }
}

}  // namespace feasiflow::flow::kernels
