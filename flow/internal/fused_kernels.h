// Kernels of the fused flow paths (inference and training), for files compiled with
// -O3 (and -march=native -ffast-math with FEASIFLOW_NATIVE) only (flow/CMakeLists.txt). Matrices are feature-major: a batch of
// B samples of n features is [n][B]; B is 1 or a multiple of kLanes.
#pragma once

#include <algorithm>
#include <cstring>

#include "flow/fused_flow.h"

namespace feasiflow::flow::kernels {

constexpr int kBlock = 64;  // samples per block; a multiple of kLanes
constexpr int kLanes = 16;
// kLanes floats as one vector (GCC vector extension: one AVX-512 register, or two AVX ones).
typedef float Lanes __attribute__((vector_size(kLanes * sizeof(float))));

// A linear map's weights wherever they are stored (FusedLinear, or FusedFlow's packed copy).
struct LinearView {
  int in = 0, out = 0;
  const float* weight_t = nullptr;  // row-major [in, out]
  const float* bias = nullptr;      // [out]
};

inline LinearView view(const FusedLinear& l) { return {l.in, l.out, l.weight_t.data(), l.bias.data()}; }

// R output rows of y = W x + b over a batch of B (multiple of kLanes) columns, feature-major:
// R accumulator vectors per kLanes columns, each input row loaded once for all R outputs.
template <int R>
inline void linear_rows(const LinearView& l, int o, const float* x, int B, float* y) {
  const int K = l.in, O = l.out;
  for (int b0 = 0; b0 < B; b0 += kLanes) {
    Lanes acc[R];
    for (int r = 0; r < R; ++r) acc[r] = Lanes{} + l.bias[o + r];
    for (int k = 0; k < K; ++k) {
      Lanes xk;
      std::memcpy(&xk, x + static_cast<std::size_t>(k) * B + b0, sizeof(Lanes));
      const float* w = l.weight_t + static_cast<std::size_t>(k) * O + o;
      for (int r = 0; r < R; ++r) acc[r] += w[r] * xk;
    }
    for (int r = 0; r < R; ++r) std::memcpy(y + static_cast<std::size_t>(o + r) * B + b0, &acc[r], sizeof(Lanes));
  }
}

// y = W x + b for a batch of B columns, feature-major ([in][B] → [out][B]); B == 1 sums the
// columns of W scaled by x (contiguous in W's transposed storage).
inline void linear(const LinearView& l, const float* x, int B, float* y) {
  if (B == 1) {
    std::copy(l.bias, l.bias + l.out, y);
    for (int k = 0; k < l.in; ++k) {
      const float* w = l.weight_t + static_cast<std::size_t>(k) * l.out;
      const float xk = x[k];
      for (int o = 0; o < l.out; ++o) y[o] += w[o] * xk;
    }
    return;
  }
  int o = 0;
  for (; o + 8 <= l.out; o += 8) linear_rows<8>(l, o, x, B, y);
  for (; o < l.out; ++o) linear_rows<1>(l, o, x, B, y);
}

inline void linear(const FusedLinear& l, const float* x, int B, float* y) { linear(view(l), x, B, y); }

inline void leaky_relu(float* v, std::size_t n, float slope) {
  for (std::size_t i = 0; i < n; ++i) v[i] = v[i] > 0.0f ? v[i] : slope * v[i];
}


// R rows k..k+R of g_in = Wᵀ g_out over a batch of B (multiple of kLanes) columns: g_in[k][b] =
// Σ_o W[o][k] g_out[o][b] = Σ_o weight_t[k][o] g_out[o][b].
template <int R>
inline void transposed_rows(const FusedLinear& l, int k, const float* g_out, int B, float* g_in) {
  const int O = l.out;
  for (int b0 = 0; b0 < B; b0 += kLanes) {
    Lanes acc[R];
    for (int r = 0; r < R; ++r) acc[r] = Lanes{};
    for (int o = 0; o < O; ++o) {
      Lanes go;
      std::memcpy(&go, g_out + static_cast<std::size_t>(o) * B + b0, sizeof(Lanes));
      for (int r = 0; r < R; ++r) acc[r] += l.weight_t[static_cast<std::size_t>(k + r) * O + o] * go;
    }
    for (int r = 0; r < R; ++r) std::memcpy(g_in + static_cast<std::size_t>(k + r) * B + b0, &acc[r], sizeof(Lanes));
  }
}

// g_in = Wᵀ g_out ([out][B] → [in][B]), B a multiple of kLanes.
inline void linear_backward_input(const FusedLinear& l, const float* g_out, int B, float* g_in) {
  int k = 0;
  for (; k + 8 <= l.in; k += 8) transposed_rows<8>(l, k, g_out, B, g_in);
  for (; k < l.in; ++k) transposed_rows<1>(l, k, g_out, B, g_in);
}

// Accumulates the weight and bias gradients of y = W x + b: g_weight_t[k][o] += Σ_b x[k][b]
// g_out[o][b], g_bias[o] += Σ_b g_out[o][b]. scratch holds B·out floats (g_out transposed).
inline void linear_backward_weight(const FusedLinear& l, const float* x, const float* g_out, int B, float* g_weight_t,
                                   float* g_bias, float* scratch) {
  const int K = l.in, O = l.out;
  for (int o = 0; o < O; ++o)
    for (int b = 0; b < B; ++b) scratch[static_cast<std::size_t>(b) * O + o] = g_out[static_cast<std::size_t>(o) * B + b];
  for (int b = 0; b < B; ++b) {
    const float* g = scratch + static_cast<std::size_t>(b) * O;
    for (int o = 0; o < O; ++o) g_bias[o] += g[o];
  }
  for (int k = 0; k < K; ++k) {
    float* gw = g_weight_t + static_cast<std::size_t>(k) * O;
    for (int b = 0; b < B; ++b) {
      const float xk = x[static_cast<std::size_t>(k) * B + b];
      const float* g = scratch + static_cast<std::size_t>(b) * O;
      for (int o = 0; o < O; ++o) gw[o] += xk * g[o];
    }
  }
}

}  // namespace feasiflow::flow::kernels
