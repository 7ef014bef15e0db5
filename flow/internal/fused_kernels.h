// Kernels of the fused flow paths (inference and training), compiled in the flow library with -O3
// (and -march=native -ffast-math with FEASIFLOW_NATIVE, flow/CMakeLists.txt). Matrices are
// feature-major: a batch of B samples of n features is [n][B]; B is 1 or a multiple of kLanes.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>
#ifdef __F16C__
#include <immintrin.h>
#endif

#include "flow/fused_flow.h"

namespace feasiflow::flow::kernels {
// Internal linkage: each file compiles these for its own flags (the library's vectorised, a
// test's portable), and no file's copy may stand in for another's at link or load time.
namespace {

constexpr int kBlock = 64;  // samples per block; a multiple of kLanes
// Floats per vector register: GCC compiles a vector type wider than the registers into spills
// through the stack, several times slower than the narrower type.
#if defined(__AVX512F__)
constexpr int kLanes = 16;
#elif defined(__AVX__)
constexpr int kLanes = 8;
#else
constexpr int kLanes = 4;
#endif
// kLanes floats as one vector (GCC vector extension: one register).
typedef float Lanes __attribute__((vector_size(kLanes * sizeof(float))));

// How weights are stored (WeightPrecision), each format widened to float32 as it is read:
// float32 as trained; bf16, the 16 high bits of a float32; IEEE binary16 (fp16).
struct Float32 {
  using Stored = float;
  static float widen(float w) { return w; }
};
struct BFloat16 {
  using Stored = std::uint16_t;
  static float widen(std::uint16_t w) {
    const std::uint32_t u = static_cast<std::uint32_t>(w) << 16;
    float f;
    std::memcpy(&f, &u, sizeof f);
    return f;
  }
};
struct Float16 {
  using Stored = std::uint16_t;
  static float widen(std::uint16_t w) {
#ifdef __F16C__
    return _cvtsh_ss(w);
#else
    const std::uint32_t sign = static_cast<std::uint32_t>(w & 0x8000u) << 16, exponent = (w >> 10) & 0x1fu, mantissa = w & 0x3ffu;
    std::uint32_t u;
    if (exponent == 0x1f) {
      u = sign | 0x7f800000u | (mantissa << 13);
    } else if (exponent != 0) {
      u = sign | ((exponent + 112) << 23) | (mantissa << 13);
    } else {
      // Zero or subnormal: mantissa · 2⁻²⁴, exact in float32.
      const float f = std::ldexp(static_cast<float>(mantissa), -24);
      std::memcpy(&u, &f, sizeof u);
      u |= sign;
    }
    float f;
    std::memcpy(&f, &u, sizeof f);
    return f;
#endif
  }
};

// Nearest bf16 / fp16 of a float32 (ties to even; fp16 overflows to ±inf from 65520 on, the
// caller checks).
inline std::uint16_t narrow_to_bfloat16(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  if ((u & 0x7fffffffu) > 0x7f800000u) return static_cast<std::uint16_t>((u >> 16) | 0x40u);  // NaN stays NaN (rounding would carry)
  u += 0x7fffu + ((u >> 16) & 1u);
  return static_cast<std::uint16_t>(u >> 16);
}
inline std::uint16_t narrow_to_float16(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  const std::uint16_t sign = static_cast<std::uint16_t>((u >> 16) & 0x8000u);
  if ((u & 0x7fffffffu) > 0x7f800000u) return static_cast<std::uint16_t>(sign | 0x7e00u);  // NaN (bits: fast math)
  const float a = std::fabs(f);
  if (!(a < 65520.0f)) return static_cast<std::uint16_t>(sign | 0x7c00u);
  if (a < 6.103515625e-05f) {
    // Subnormal: a multiple of 2⁻²⁴, rounded to nearest even.
    return static_cast<std::uint16_t>(sign | static_cast<std::uint16_t>(std::nearbyint(std::ldexp(a, 24))));
  }
  std::uint32_t b;
  std::memcpy(&b, &a, sizeof b);
  b += 0xfffu + ((b >> 13) & 1u);  // round the 13 dropped bits to nearest even
  return static_cast<std::uint16_t>(sign | (((b >> 23) - 112) << 10) | ((b >> 13) & 0x3ffu));
}

// Outputs per tile of a tiled weight matrix: enough accumulator vectors to keep the FMA units busy.
constexpr int kTile = 32;
// How far ahead of a tile's reads the single-sample kernel asks for its weights: the hardware
// prefetcher alone leaves a 16-bit flow's stream about half as fast (docs/results/flow-speed.md).
constexpr std::size_t kPrefetchBytes = 2048;
static_assert(kTile % kLanes == 0 && kTile % 8 == 0, "a weight tile holds whole vectors and whole groups of 8 outputs");

// A linear map's weights wherever they are stored, in format F (Float32, BFloat16 or Float16):
// FusedLinear's rows [in][out], or FusedFlow's tiled copy — the outputs in tiles of kTile (the
// last padded with zero weights), each tile [in][kTile] — so that one sample's product keeps a
// tile's outputs in registers over the whole of k while it reads the weights in one stream.
template <class F = Float32>
struct LinearView {
  int in = 0, out = 0;
  const typename F::Stored* weight_t = nullptr;  // [in, out] rows, or tiled
  const float* bias = nullptr;                   // [out]
  bool tiled = false;
  // The weights of outputs o.. (within one tile when tiled) for input k: weights(k, o)[r].
  const typename F::Stored* weights(int k, int o) const {
    if (!tiled) return weight_t + static_cast<std::size_t>(k) * out + o;
    return weight_t + static_cast<std::size_t>(o / kTile) * in * kTile + static_cast<std::size_t>(k) * kTile + o % kTile;
  }
};

// Floats in a tiled matrix of in × out weights.
inline std::size_t tiled_size(int in, int out) { return static_cast<std::size_t>((out + kTile - 1) / kTile) * in * kTile; }

inline LinearView<Float32> view(const FusedLinear& l) { return {l.in, l.out, l.weight_t.data(), l.bias.data()}; }

// v += (kLanes stored weights, widened) · x.
template <class F>
inline void add_widened_lanes(const typename F::Stored* w, float x, Lanes& v) {
  Lanes wide;
#ifdef __F16C__
  if constexpr (std::is_same_v<F, Float16>) {
    // GCC does not vectorise binary16 widening in a loop; F16C widens 8 at once.
    for (int i = 0; i < kLanes; i += 8) {
      const __m256 eight = _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(w + i)));
      std::memcpy(reinterpret_cast<char*>(&wide) + i * sizeof(float), &eight, sizeof eight);
    }
    v += wide * x;
    return;
  }
#endif
  if constexpr (std::is_same_v<F, Float32>) {
    std::memcpy(&wide, w, sizeof wide);
  } else {
    for (int i = 0; i < kLanes; ++i) wide[i] = F::widen(w[i]);
  }
  v += wide * x;
}

// R output rows of y = W x + b over a batch of B (multiple of kLanes) columns, feature-major:
// R accumulator vectors per kLanes columns, each input row loaded once for all R outputs.
template <int R, class F>
inline void linear_rows(const LinearView<F>& l, int o, const float* x, int B, float* y) {
  const int K = l.in;
  for (int b0 = 0; b0 < B; b0 += kLanes) {
    Lanes acc[R];
    for (int r = 0; r < R; ++r) acc[r] = Lanes{} + l.bias[o + r];
    for (int k = 0; k < K; ++k) {
      Lanes xk;
      std::memcpy(&xk, x + static_cast<std::size_t>(k) * B + b0, sizeof(Lanes));
      const typename F::Stored* w = l.weights(k, o);
      for (int r = 0; r < R; ++r) acc[r] += F::widen(w[r]) * xk;
    }
    for (int r = 0; r < R; ++r) std::memcpy(y + static_cast<std::size_t>(o + r) * B + b0, &acc[r], sizeof(Lanes));
  }
}

// y = W x + b for one sample of a tiled matrix: each tile's kTile outputs accumulate in registers.
template <class F>
inline void linear_one_tiled(const LinearView<F>& l, const float* x, float* y) {
  for (int o0 = 0; o0 < l.out; o0 += kTile) {
    const typename F::Stored* w = l.weights(0, o0);
    constexpr int kVectors = kTile / kLanes;
    Lanes acc[kVectors];
    for (Lanes& a : acc) a = Lanes{};
    for (int k = 0; k < l.in; ++k, w += kTile) {
      for (std::size_t line = 0; line < kTile * sizeof(*w); line += 64) {
        // As an integer: the address may lie past the buffer's end (a prefetch never faults).
        __builtin_prefetch(reinterpret_cast<const void*>(reinterpret_cast<std::uintptr_t>(w) + kPrefetchBytes + line));
      }
      for (int v = 0; v < kVectors; ++v) add_widened_lanes<F>(w + v * kLanes, x[k], acc[v]);
    }
    float sums[kTile];
    std::memcpy(sums, acc, sizeof sums);
    for (int j = 0; j < kTile && o0 + j < l.out; ++j) y[o0 + j] = l.bias[o0 + j] + sums[j];
  }
}

// y = W x + b for a batch of B columns, feature-major ([in][B] → [out][B]). B == 1: tiled, by
// tiles; in rows, as the sum of W's rows scaled by x (each row contiguous).
template <class F>
inline void linear(const LinearView<F>& l, const float* x, int B, float* y) {
  if (B == 1 && l.tiled) return linear_one_tiled(l, x, y);
  if (B == 1) {
    std::copy(l.bias, l.bias + l.out, y);
    for (int k = 0; k < l.in; ++k) {
      const typename F::Stored* w = l.weights(k, 0);
      for (int o = 0; o < l.out; ++o) y[o] += F::widen(w[o]) * x[k];
    }
    return;
  }
  int o = 0;
  // A tile holds whole groups of 8 outputs.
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

}  // namespace
}  // namespace feasiflow::flow::kernels
