#include <gtest/gtest.h>

#include <cmath>

#include "flow/normalizing_flow.h"

namespace feasiflow {
namespace {

using flow::NormalizingFlow;

// A flow whose couplings are not the identity: random weights in every layer.
NormalizingFlow random_flow(int64_t dim, int64_t blocks, bool act_norm) {
  NormalizingFlow f = flow::make_real_nvp(dim, blocks, 16, act_norm);
  torch::NoGradGuard no_grad;
  for (auto& p : f->parameters()) p.copy_(0.05 * torch::randn_like(p));
  return f;
}

TEST(NormalizingFlow, DeepStackIsInvertible) {
  torch::manual_seed(0);
  NormalizingFlow f = random_flow(6, 40, true);
  f->to(torch::kFloat64);
  f->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::randn({50, 6}, torch::kFloat64);
  const auto [z, inverse_log_det] = f->inverse(x);
  const auto [back, forward_log_det] = f->forward(z);
  EXPECT_LT((back - x).abs().max().item<double>(), 1e-5);
  EXPECT_LT((inverse_log_det + forward_log_det).abs().max().item<double>(), 1e-8);
}

TEST(NormalizingFlow, LogDetEqualsTheAutogradJacobian) {
  torch::manual_seed(1);
  NormalizingFlow f = random_flow(4, 6, true);
  f->to(torch::kFloat64);
  f->eval();
  for (int trial = 0; trial < 5; ++trial) {
    const torch::Tensor x = torch::randn({1, 4}, torch::kFloat64).requires_grad_(true);
    const auto [z, log_det] = f->inverse(x);
    torch::Tensor jacobian = torch::zeros({4, 4}, torch::kFloat64);
    for (int64_t i = 0; i < 4; ++i) {
      jacobian[i] = torch::autograd::grad({z[0][i]}, {x}, {}, true)[0][0];
    }
    const auto [sign, log_abs_det] = torch::linalg_slogdet(jacobian);
    EXPECT_NEAR(log_det.item<double>(), log_abs_det.item<double>(), 1e-9);
  }
}

TEST(NormalizingFlow, LogLikelihoodIsBasePlusLogDet) {
  torch::manual_seed(2);
  NormalizingFlow f = random_flow(3, 4, false);
  const torch::Tensor x = torch::randn({7, 3});
  const flow::LogLikelihood l = f->log_likelihood(x);
  EXPECT_LT((l.log_q - l.base - l.log_det).abs().max().item<double>(), 1e-5);
  EXPECT_EQ(l.latent.sizes(), x.sizes());
}

// Two interleaved half circles with noise, standardised.
torch::Tensor two_moons(int64_t n, double noise) {
  const torch::Tensor t = torch::rand({n}) * M_PI;
  const torch::Tensor upper = torch::rand({n}) < 0.5;
  const torch::Tensor x = torch::where(upper, torch::cos(t), 1.0 - torch::cos(t));
  const torch::Tensor y = torch::where(upper, torch::sin(t), 0.5 - torch::sin(t));
  torch::Tensor p = torch::stack({x, y}, 1) + noise * torch::randn({n, 2});
  return (p - torch::tensor({0.5, 0.25}).to(torch::kFloat32)) / torch::tensor({0.87, 0.5}).to(torch::kFloat32);
}

NormalizingFlow fitted_two_moons_flow() {
  torch::manual_seed(3);
  NormalizingFlow f = flow::make_real_nvp(2, 8, 32);
  torch::optim::Adam optimiser(f->parameters(), torch::optim::AdamOptions(3e-3));
  for (int step = 0; step < 700; ++step) {
    const torch::Tensor loss = -f->log_likelihood(two_moons(256, 0.06)).log_q.mean();
    optimiser.zero_grad();
    loss.backward();
    optimiser.step();
  }
  f->eval();
  return f;
}

TEST(NormalizingFlow, TrainedTwoDimensionalDensityIntegratesToOne) {
  NormalizingFlow f = fitted_two_moons_flow();
  torch::NoGradGuard no_grad;
  const int n = 300;
  const double lo = -5.0, hi = 5.0, step = (hi - lo) / n;  // the data lie within ±2.5
  const torch::Tensor axis = torch::arange(n, torch::kFloat64).mul(step).add(lo + step / 2).to(torch::kFloat32);
  const auto grid = torch::meshgrid({axis, axis}, "ij");
  const torch::Tensor points = torch::stack({grid[0].reshape(-1), grid[1].reshape(-1)}, 1);
  const torch::Tensor log_q = f->log_likelihood(points).log_q;
  // Far out, z may overflow (log q = −∞, density 0); nothing may be NaN.
  ASSERT_FALSE(log_q.isnan().any().item<bool>());
  const double mass = log_q.to(torch::kFloat64).exp().sum().item<double>() * step * step;
  EXPECT_NEAR(mass, 1.0, 0.02);
}

TEST(NormalizingFlow, BeatsAGaussianOnTwoMoons) {
  NormalizingFlow f = fitted_two_moons_flow();
  torch::NoGradGuard no_grad;
  torch::manual_seed(99);
  const torch::Tensor train = two_moons(4000, 0.06).to(torch::kFloat64), held_out = two_moons(4000, 0.06);
  // The best Gaussian: maximum-likelihood mean and full covariance of the training sample.
  const torch::Tensor mean = train.mean(0), centred = train - mean;
  const torch::Tensor cov = centred.t().matmul(centred) / train.size(0);
  const torch::Tensor u = held_out.to(torch::kFloat64) - mean;
  const torch::Tensor mahalanobis = (u.matmul(torch::linalg_inv(cov)) * u).sum(1);
  const double gaussian = (-0.5 * mahalanobis - 0.5 * std::log(torch::det(cov).item<double>()) - std::log(2 * M_PI)).mean().item<double>();
  const double nf = f->log_likelihood(held_out).log_q.mean().item<double>();
  EXPECT_GT(nf, gaussian + 0.3) << "flow " << nf << " vs Gaussian " << gaussian;
}

TEST(ActNorm, FirstInverseStandardisesTheData) {
  flow::ActNorm norm(3);
  norm->train();
  const torch::Tensor x = torch::randn({500, 3}) * torch::tensor({2.0F, 0.5F, 7.0F}) + torch::tensor({1.0F, -3.0F, 4.0F});
  const torch::Tensor z = norm->inverse(x).first;
  EXPECT_LT(z.mean(0).abs().max().item<double>(), 1e-4);
  EXPECT_LT((z.std(0, false) - 1.0).abs().max().item<double>(), 1e-4);
  const torch::Tensor again = norm->inverse(x * 2.0).first;  // initialised once only
  EXPECT_GT(again.std(0, false).min().item<double>(), 1.5);
}

}  // namespace
}  // namespace feasiflow

namespace feasiflow {
namespace {

flow::ResampledGaussian shaped_base(int64_t truncation) {
  torch::manual_seed(4);
  flow::ResampledGaussian base(2, truncation);
  torch::NoGradGuard no_grad;
  for (auto& p : base->parameters()) p.copy_(2.0 * torch::randn_like(p));  // a clearly non-Gaussian shape
  base->eval();
  base->estimate_normaliser(400000);
  return base;
}

TEST(ResampledGaussian, DensityIntegratesToOne) {
  for (int64_t truncation : {2, 100}) {
    flow::ResampledGaussian base = shaped_base(truncation);
    torch::NoGradGuard no_grad;
    const int n = 300;
    const double lo = -6.0, hi = 6.0, step = (hi - lo) / n;
    const torch::Tensor axis = torch::arange(n, torch::kFloat32).mul(step).add(lo + step / 2);
    const auto grid = torch::meshgrid({axis, axis}, "ij");
    const torch::Tensor points = torch::stack({grid[0].reshape(-1), grid[1].reshape(-1)}, 1);
    const double mass = base->log_prob(points).to(torch::kFloat64).exp().sum().item<double>() * step * step;
    EXPECT_NEAR(mass, 1.0, 0.01) << "T = " << truncation;
  }
}

// Samples follow the density: their mean and second moments equal the density's (computed by
// importance weighting standard-normal draws with p/π).
TEST(ResampledGaussian, SamplesMatchTheDensity) {
  flow::ResampledGaussian base = shaped_base(100);
  torch::NoGradGuard no_grad;
  torch::manual_seed(8);
  const torch::Tensor draws = torch::randn({400000, 2});
  const torch::Tensor log_gauss = -0.5 * (draws * draws).sum(1) - std::log(2.0 * M_PI);
  const torch::Tensor weight = (base->log_prob(draws) - log_gauss).exp().unsqueeze(1);
  const torch::Tensor samples = base->sample(200000);
  const torch::Tensor mean_density = (weight * draws).mean(0), mean_samples = samples.mean(0);
  const torch::Tensor square_density = (weight * draws * draws).mean(0), square_samples = (samples * samples).mean(0);
  EXPECT_LT((mean_density - mean_samples).abs().max().item<double>(), 0.02);
  EXPECT_LT((square_density - square_samples).abs().max().item<double>(), 0.03);
  EXPECT_GT((mean_samples).abs().max().item<double>(), 0.05);  // the shape is not the plain Gaussian
}

TEST(ResampledGaussian, TrainsAsAFlowBase) {
  torch::manual_seed(6);
  std::vector<flow::FlowLayer> layers;
  flow::NormalizingFlow f(std::move(layers), flow::BaseDistribution(std::static_pointer_cast<flow::BaseDistributionImpl>(flow::ResampledGaussian(2).ptr())));
  torch::optim::Adam optimiser(f->parameters(), torch::optim::AdamOptions(1e-2));
  const torch::Tensor data = torch::randn({2000, 2}) * 0.4 + torch::tensor({1.0F, -0.5F});
  double first = 0, last = 0;
  for (int step = 0; step < 200; ++step) {
    const torch::Tensor loss = -f->log_likelihood(data).log_q.mean();
    if (step == 0) first = loss.item<double>();
    last = loss.item<double>();
    optimiser.zero_grad();
    loss.backward();
    optimiser.step();
  }
  EXPECT_LT(last, first - 0.2);
}

}  // namespace
}  // namespace feasiflow
