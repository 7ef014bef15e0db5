#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>

#include "flow/fused_flow.h"
#include "flow/internal/fused_kernels.h"
#include "flow/normalizing_flow.h"

namespace feasiflow {
namespace {

using flow::NormalizingFlow;

NormalizingFlow random_flow(bool act_norm, bool resampled) {
  flow::BaseDistribution base{nullptr};
  if (resampled) base = flow::as<flow::BaseDistribution>(flow::ResampledGaussian(7));
  NormalizingFlow f = flow::make_real_nvp(7, 5, 12, act_norm, 5.0, base);
  torch::NoGradGuard no_grad;
  for (auto& p : f->parameters()) p.copy_(0.2 * torch::randn_like(p));
  return f;
}

// The 16-bit weight forms round to nearest (ties to even) and widen exactly.
TEST(FusedKernels, SixteenBitFormsRoundToNearestAndWidenExactly) {
  using flow::kernels::BFloat16;
  using flow::kernels::Float16;
  using flow::kernels::narrow_to_bfloat16;
  using flow::kernels::narrow_to_float16;
  // Known bit patterns of IEEE binary16.
  EXPECT_EQ(narrow_to_float16(1.0f), 0x3c00);
  EXPECT_EQ(narrow_to_float16(-2.0f), 0xc000);
  EXPECT_EQ(narrow_to_float16(65504.0f), 0x7bff);
  EXPECT_EQ(narrow_to_float16(1e6f), 0x7c00);
  EXPECT_EQ(narrow_to_float16(std::ldexp(1.0f, -24)), 0x0001);  // the smallest subnormal
  EXPECT_EQ(narrow_to_float16(std::ldexp(1.0f, -14)), 0x0400);  // the smallest normal
  EXPECT_EQ(narrow_to_float16(1.0f + std::ldexp(1.0f, -11)), 0x3c00);                          // a tie: to even
  EXPECT_EQ(narrow_to_float16(1.0f + 3 * std::ldexp(1.0f, -11)), 0x3c02);                      // a tie: to even
  EXPECT_EQ(narrow_to_float16(std::numeric_limits<float>::quiet_NaN()) & 0x7c00, 0x7c00);
  EXPECT_EQ(Float16::widen(0x3555), 0.333251953125f);
  EXPECT_EQ(Float16::widen(0x8001), -std::ldexp(1.0f, -24));
  EXPECT_EQ(narrow_to_bfloat16(1.0f), 0x3f80);
  EXPECT_EQ(narrow_to_bfloat16(1.0f + std::ldexp(1.0f, -8)), 0x3f80);      // a tie: to even
  EXPECT_EQ(narrow_to_bfloat16(1.0f + 3 * std::ldexp(1.0f, -8)), 0x3f82);  // a tie: to even
  EXPECT_EQ(BFloat16::widen(0xc040), -3.0f);
  // A NaN stays a NaN whatever its payload (rounding its mantissa up would carry into the sign).
  for (const std::uint32_t bits : {0x7fffffffu, 0x7f800001u, 0xffc00000u}) {
    float nan;
    std::memcpy(&nan, &bits, sizeof nan);
    const std::uint16_t b = narrow_to_bfloat16(nan);
    EXPECT_TRUE((b & 0x7f80) == 0x7f80 && (b & 0x7f) != 0) << std::hex << bits << " → " << b;
  }
  // Every value in range comes back within half a unit in the last place.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> exponent(-13.0f, 15.0f);
  for (int i = 0; i < 10000; ++i) {
    const float x = (i % 2 ? -1.0f : 1.0f) * std::exp2(exponent(rng));
    EXPECT_LE(std::fabs(Float16::widen(narrow_to_float16(x)) - x), std::ldexp(std::fabs(x), -11) * 1.0001f) << x;
    EXPECT_LE(std::fabs(BFloat16::widen(narrow_to_bfloat16(x)) - x), std::ldexp(std::fabs(x), -8) * 1.0001f) << x;
  }
}

// A float16 flow refuses a weight that float16 cannot hold, instead of scoring with infinities.
TEST(FusedKernels, Float16RefusesAWeightOutsideItsRange) {
  flow::FusedFlowWeights w;
  w.dim = 2;
  flow::FusedLayer coupling;
  coupling.kind = flow::FusedLayer::Kind::affine_coupling;
  coupling.passive = 1;
  coupling.mlp[0] = {1, 2, {1e5f, 0.5f}, {0.0f, 0.0f}};
  coupling.mlp[1] = {2, 2, {1, 0, 0, 1}, {0.0f, 0.0f}};
  coupling.mlp[2] = {2, 2, {1, 0, 0, 1}, {0.0f, 0.0f}};
  w.layers = {coupling};
  w.base_loc = {0.0f, 0.0f};
  w.base_log_scale = {0.0f, 0.0f};
  EXPECT_THROW(flow::FusedFlow(w, flow::WeightPrecision::float16), std::invalid_argument);
  EXPECT_NO_THROW(flow::FusedFlow(w, flow::WeightPrecision::bfloat16));
}

// The fused trainer's loss and gradients equal LibTorch's autograd on the same flow and batch
// (40 rows: two chunks, each padded to whole lane blocks).
TEST(FusedTraining, GradientsEqualAutograd) {
  for (const bool act_norm : {false, true}) {
    SCOPED_TRACE(act_norm ? "with ActNorm" : "without ActNorm");
    torch::manual_seed(3);
    NormalizingFlow f = random_flow(act_norm, false);
    f->eval();  // ActNorm as plain parameters (no data initialisation)
    const torch::Tensor x = torch::randn({40, 7});
    const torch::Tensor loss = -f->log_likelihood(x).log_q.mean();
    loss.backward();

    flow::FusedFlowTrainer trainer(flow::fuse(f), 1e-3);
    const auto base = [&](const float* z, int n, int loss_rows, float* log_prob, float* dloss_dz) {
      const torch::Tensor zt = torch::from_blob(const_cast<float*>(z), {n, 7}, torch::kFloat32).clone().requires_grad_(true);
      const torch::Tensor lp = f->base->log_prob(zt);
      const torch::Tensor g = torch::autograd::grad({-lp.sum() / loss_rows}, {zt})[0].contiguous();
      std::copy_n(lp.detach().contiguous().data_ptr<float>(), n, log_prob);
      std::copy_n(g.data_ptr<float>(), n * 7, dloss_dz);
    };
    const double fused_loss = trainer.compute_gradients(x.contiguous().data_ptr<float>(), 40, base);
    EXPECT_NEAR(fused_loss, loss.item<double>(), 1e-4 * std::abs(loss.item<double>()));

    // The autograd gradients in the fused layout: a copy of the flow whose parameters are them.
    NormalizingFlow grads = random_flow(act_norm, false);
    {
      torch::NoGradGuard no_grad;
      auto from = f->parameters(), to = grads->parameters();
      ASSERT_EQ(from.size(), to.size());
      for (std::size_t i = 0; i < from.size(); ++i) to[i].copy_(from[i].grad());
    }
    const flow::FusedFlowWeights expected = flow::fuse(grads), actual = trainer.gradients();
    double worst = 0.0;
    for (std::size_t l = 0; l < expected.layers.size(); ++l) {
      const auto& e = expected.layers[l];
      const auto& a = actual.layers[l];
      // Relative to the tensor's largest gradient: float32 rounding scales with it.
      auto compare = [&](const std::vector<float>& u, const std::vector<float>& v) {
        ASSERT_EQ(u.size(), v.size());
        float scale = 1.0f;
        for (float g : u) scale = std::max(scale, std::abs(g));
        for (std::size_t i = 0; i < u.size(); ++i) worst = std::max(worst, static_cast<double>(std::abs(u[i] - v[i]) / scale));
      };
      for (int j = 0; j < 3; ++j) {
        compare(e.mlp[j].weight_t, a.mlp[j].weight_t);
        compare(e.mlp[j].bias, a.mlp[j].bias);
      }
      compare(e.loc, a.loc);
      compare(e.log_scale, a.log_scale);
    }
    EXPECT_LT(worst, 1e-4);
  }
}

// fuse and unfuse_layers are inverse: a flow written back from its fused weights scores the same.
TEST(FusedTraining, UnfuseRestoresTheModules) {
  torch::manual_seed(4);
  NormalizingFlow a = random_flow(true, true), b = random_flow(true, true);
  flow::unfuse_layers(flow::fuse(a), b);
  // The base is not part of the layers: copy it as the trainer's caller would keep it.
  {
    torch::NoGradGuard no_grad;
    auto from = a->base->parameters(), to = b->base->parameters();
    for (std::size_t i = 0; i < from.size(); ++i) to[i].copy_(from[i]);
    b->base->buffers()[0].copy_(a->base->buffers()[0]);
  }
  a->eval();
  b->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::randn({9, 7});
  EXPECT_LT((a->inverse(x).first - b->inverse(x).first).abs().max().item<double>(), 1e-6);
}

// Data-parallel shares: the losses and gradients of the shares of a batch (an empty one among
// them), each taken over the whole batch's row count, sum to the whole batch's; and
// all_reduce_gradients hands the kept gradients to the group's sum and keeps what it returns.
TEST(FusedTraining, SharesOfABatchSumToTheWholeBatch) {
  torch::manual_seed(5);
  NormalizingFlow f = random_flow(false, false);
  f->eval();
  const torch::Tensor x = torch::randn({40, 7}).contiguous();
  const auto base = [&](const float* z, int n, int loss_rows, float* log_prob, float* dloss_dz) {
    const torch::Tensor zt = torch::from_blob(const_cast<float*>(z), {n, 7}, torch::kFloat32).clone().requires_grad_(true);
    const torch::Tensor lp = f->base->log_prob(zt);
    const torch::Tensor g = torch::autograd::grad({-lp.sum() / loss_rows}, {zt}, {}, {}, false, /*allow_unused=*/true)[0];
    if (n == 0) return;
    std::copy_n(lp.detach().contiguous().data_ptr<float>(), n, log_prob);
    std::copy_n(g.contiguous().data_ptr<float>(), n * 7, dloss_dz);
  };
  const float* rows = x.data_ptr<float>();
  flow::FusedFlowTrainer whole(flow::fuse(f), 1e-3), none(flow::fuse(f), 1e-3), first(flow::fuse(f), 1e-3), rest(flow::fuse(f), 1e-3);
  const double loss = whole.compute_gradients(rows, 40, base);
  EXPECT_EQ(none.compute_gradients(rows, 0, base, 40), 0.0);
  const double shares = first.compute_gradients(rows, 17, base, 40) + rest.compute_gradients(rows + 17 * 7, 23, base, 40);
  EXPECT_NEAR(shares, loss, 1e-5 * std::abs(loss));

  const auto flat = [](const flow::FusedFlowWeights& w) {
    std::vector<float> out;
    for (const auto& layer : w.layers) {
      for (const auto& l : layer.mlp) {
        out.insert(out.end(), l.weight_t.begin(), l.weight_t.end());
        out.insert(out.end(), l.bias.begin(), l.bias.end());
      }
    }
    return out;
  };
  const std::vector<float> expected = flat(whole.gradients()), a = flat(first.gradients()), b = flat(rest.gradients()),
                           zero = flat(none.gradients());
  ASSERT_EQ(a.size(), expected.size());
  float scale = 1.0f, worst = 0.0f;
  for (float g : expected) scale = std::max(scale, std::abs(g));
  for (std::size_t i = 0; i < expected.size(); ++i) {
    worst = std::max(worst, std::abs(a[i] + b[i] - expected[i]) / scale);
    ASSERT_EQ(zero[i], 0.0f);
  }
  EXPECT_LT(worst, 1e-5);

  // A smaller batch after a larger one (one chunk after two): its own gradient, nothing of the last.
  flow::FusedFlowTrainer fresh(flow::fuse(f), 1e-3);
  fresh.compute_gradients(rows, 10, base);
  first.compute_gradients(rows, 10, base);
  EXPECT_EQ(flat(first.gradients()), flat(fresh.gradients()));

  // A group of two processes holding the same gradient: the sum is twice it.
  std::size_t handed = 0;
  whole.all_reduce_gradients([&](float* values, std::size_t count) {
    handed = count;
    for (std::size_t i = 0; i < count; ++i) values[i] *= 2.0f;
  });
  EXPECT_EQ(handed, expected.size());
  const std::vector<float> doubled = flat(whole.gradients());
  for (std::size_t i = 0; i < expected.size(); ++i) ASSERT_NEAR(doubled[i], 2.0f * expected[i], 1e-6f * scale);
}

}  // namespace
}  // namespace feasiflow
