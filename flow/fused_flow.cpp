// Compiled with -O3, and with -march=native -ffast-math unless FEASIFLOW_NATIVE is off
// (flow/CMakeLists.txt): the loops below vectorise, exp and tanh included (glibc's vector math). Nothing here checks for non-finite values; the
// caller does (FlowModel::score).
#include "flow/fused_flow.h"

#include "flow/internal/fused_inverse_layer.h"
#include "flow/internal/fused_kernels.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>

namespace feasiflow::flow {

using kernels::kBlock;
using kernels::kLanes;
using kernels::leaky_relu;
using kernels::linear;


FusedFlow::FusedFlow(FusedFlowWeights weights, WeightPrecision precision) : weights_(std::move(weights)), precision_(precision) {
  if (weights_.dim <= 0) throw std::invalid_argument("fused flow: dimension must be positive");
  max_width_ = weights_.dim;
  for (const FusedLayer& layer : weights_.layers) {
    for (const FusedLinear& l : layer.mlp) max_width_ = std::max(max_width_, l.out);
  }
  for (const FusedLinear& l : weights_.acceptance) max_width_ = std::max(max_width_, l.out);
  std::size_t weight_count = 0, bias_count = 0;
  for (const FusedLayer& layer : weights_.layers) {
    for (const FusedLinear& l : layer.mlp) weight_count += kernels::tiled_size(l.in, l.out), bias_count += l.bias.size();
  }
  const bool compact = precision_ != WeightPrecision::float32;
  packed_.reserve(compact ? bias_count : weight_count + bias_count);
  compact_.reserve(compact ? weight_count : 0);
  packed_mlp_.resize(weights_.layers.size());
  for (std::size_t i = weights_.layers.size(); i-- > 0;) {
    for (int m = 0; m < 3; ++m) {
      FusedLinear& l = weights_.layers[i].mlp[m];
      PackedLinear& p = packed_mlp_[i][static_cast<std::size_t>(m)];
      p.in = l.in;
      p.out = l.out;
      // The weights in tiles of kTile outputs (kernels::LinearView), the last tile's padding 0.
      std::vector<float> tiled(kernels::tiled_size(l.in, l.out), 0.0f);
      for (int o = 0; o < l.out; ++o)
        for (int k = 0; k < l.in; ++k) {
          tiled[static_cast<std::size_t>(o / kernels::kTile) * l.in * kernels::kTile + static_cast<std::size_t>(k) * kernels::kTile +
                o % kernels::kTile] = l.weight_t[static_cast<std::size_t>(k) * l.out + o];
        }
      if (compact) {
        p.weight_t = compact_.size();
        for (const float w : tiled) {
          if (precision_ == WeightPrecision::bfloat16) {
            compact_.push_back(kernels::narrow_to_bfloat16(w));
          } else {
            // From 65520 on a float rounds to infinity in float16.
            if (!(std::fabs(w) < 65520.0f)) throw std::invalid_argument("fused flow: a weight outside float16's range");
            compact_.push_back(kernels::narrow_to_float16(w));
          }
        }
      } else {
        p.weight_t = packed_.size();
        packed_.insert(packed_.end(), tiled.begin(), tiled.end());
      }
      p.bias = packed_.size();
      packed_.insert(packed_.end(), l.bias.begin(), l.bias.end());
      l.weight_t = {};
      l.bias = {};
    }
  }
}

template <class Format>
void FusedFlow::coupling_mlp(std::size_t index, const float* x, int B, float* h1, float* h2, float* p) const {
  const typename Format::Stored* weights;
  if constexpr (std::is_same_v<Format, kernels::Float32>) {
    weights = packed_.data();
  } else {
    weights = compact_.data();
  }
  const auto mlp = [&](int m) {
    const PackedLinear& l = packed_mlp_[index][static_cast<std::size_t>(m)];
    return kernels::LinearView<Format>{l.in, l.out, weights + l.weight_t, packed_.data() + l.bias, true};
  };
  const FusedLayer& layer = weights_.layers[index];
  const float slope = weights_.negative_slope;
  linear(mlp(0), x, B, h1);
  leaky_relu(h1, static_cast<std::size_t>(layer.mlp[0].out) * B, slope);
  linear(mlp(1), h1, B, h2);
  leaky_relu(h2, static_cast<std::size_t>(layer.mlp[1].out) * B, slope);
  linear(mlp(2), h2, B, p);
}

void FusedFlow::block(const float* x_rows, int n, float* log_q, float* base, float* log_det, float* latent) const {
  const int d = weights_.dim;
  // One sample: plain vectors; several: padded to whole lanes.
  const int B = n == 1 ? 1 : (n + kLanes - 1) / kLanes * kLanes;
  std::vector<float> x(static_cast<std::size_t>(d) * B, 0.0f), h1(static_cast<std::size_t>(max_width_) * B),
      h2(static_cast<std::size_t>(max_width_) * B), p(static_cast<std::size_t>(max_width_) * B);
  std::vector<float> ld(B, 0.0f);
  for (int s = 0; s < n; ++s)
    for (int i = 0; i < d; ++i) x[static_cast<std::size_t>(i) * B + s] = x_rows[static_cast<std::size_t>(s) * d + i];

  const float slope = weights_.negative_slope;
  for (std::size_t index = weights_.layers.size(); index-- > 0;) {
    kernels::inverse_layer(weights_.layers[index], d, B, x, ld.data(), p.data(), nullptr, [&](const float* passive, float* out) {
      switch (precision_) {
        case WeightPrecision::float32:
          coupling_mlp<kernels::Float32>(index, passive, B, h1.data(), h2.data(), out);
          break;
        case WeightPrecision::bfloat16:
          coupling_mlp<kernels::BFloat16>(index, passive, B, h1.data(), h2.data(), out);
          break;
        case WeightPrecision::float16:
          coupling_mlp<kernels::Float16>(index, passive, B, h1.data(), h2.data(), out);
          break;
      }
    });
  }

  const double log_2pi = std::log(2.0 * M_PI);
  std::vector<float> base_term(B, static_cast<float>(-0.5 * d * log_2pi));
  if (weights_.base == FusedFlowWeights::Base::gaussian) {
    for (int i = 0; i < d; ++i) {
      const float loc = weights_.base_loc[i], ls = weights_.base_log_scale[i], inv = std::exp(-ls);
      const float* row = x.data() + static_cast<std::size_t>(i) * B;
      for (int b = 0; b < B; ++b) {
        const float u = (row[b] - loc) * inv;
        base_term[b] -= 0.5f * u * u + ls;
      }
    }
  } else {
    linear(weights_.acceptance[0], x.data(), B, h1.data());
    leaky_relu(h1.data(), static_cast<std::size_t>(weights_.acceptance[0].out) * B, slope);
    linear(weights_.acceptance[1], h1.data(), B, h2.data());
    leaky_relu(h2.data(), static_cast<std::size_t>(weights_.acceptance[1].out) * B, slope);
    linear(weights_.acceptance[2], h2.data(), B, p.data());
    const double Z = weights_.normaliser, alpha = std::pow(1.0 - Z, weights_.truncation - 1);
    for (int i = 0; i < d; ++i) {
      const float* row = x.data() + static_cast<std::size_t>(i) * B;
      for (int b = 0; b < B; ++b) base_term[b] -= 0.5f * row[b] * row[b];
    }
    for (int b = 0; b < B; ++b) {
      const double a = 1.0 / (1.0 + std::exp(-static_cast<double>(p[b])));
      base_term[b] += static_cast<float>(std::log((1.0 - alpha) * a / Z + alpha));
    }
  }

  for (int s = 0; s < n; ++s) {
    base[s] = base_term[s];
    log_det[s] = ld[s];
    log_q[s] = base_term[s] + ld[s];
  }
  if (latent) {
    for (int s = 0; s < n; ++s)
      for (int i = 0; i < d; ++i) latent[static_cast<std::size_t>(s) * d + i] = x[static_cast<std::size_t>(i) * B + s];
  }
}

void FusedFlow::log_likelihood(const float* x, std::int64_t n, float* log_q, float* base, float* log_det, float* latent) const {
  const int d = weights_.dim;
  const std::int64_t blocks = (n + kBlock - 1) / kBlock;
  tbb::parallel_for(std::int64_t{0}, blocks, [&](std::int64_t blk) {
    const std::int64_t begin = blk * kBlock, count = std::min<std::int64_t>(kBlock, n - begin);
    block(x + begin * d, static_cast<int>(count), log_q + begin, base + begin, log_det + begin,
          latent ? latent + begin * d : nullptr);
  });
}

}  // namespace feasiflow::flow
