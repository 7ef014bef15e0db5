#include <gtest/gtest.h>

#include <sstream>

#include "flow/fused_flow.h"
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
    const auto base = [&](const float* z, int n, float* log_prob, float* dloss_dz) {
      const torch::Tensor zt = torch::from_blob(const_cast<float*>(z), {n, 7}, torch::kFloat32).clone().requires_grad_(true);
      const torch::Tensor lp = f->base->log_prob(zt);
      const torch::Tensor g = torch::autograd::grad({-lp.mean()}, {zt})[0].contiguous();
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

}  // namespace
}  // namespace feasiflow
