#include "flow/normalizing_flow.h"

#include <cmath>

namespace feasiflow::flow {

AffineCouplingImpl::AffineCouplingImpl(int64_t dim, int64_t hidden, double clamp)
    : d1(dim / 2), d2(dim - dim / 2), scale_clamp(clamp) {
  torch::nn::Linear last(hidden, 2 * d2);
  mlp = register_module("mlp", torch::nn::Sequential(torch::nn::Linear(d1, hidden), torch::nn::LeakyReLU(),
                                                     torch::nn::Linear(hidden, hidden), torch::nn::LeakyReLU(), last));
  torch::NoGradGuard no_grad;
  last->weight.zero_();
  last->bias.zero_();
}

std::pair<torch::Tensor, torch::Tensor> AffineCouplingImpl::shift_and_log_scale(const torch::Tensor& passive) {
  const torch::Tensor p = mlp->forward(passive);
  // Interleaved: even outputs shift, odd outputs log-scale.
  const torch::Tensor raw = p.slice(1, 1, 2 * d2, 2);
  return {p.slice(1, 0, 2 * d2, 2), scale_clamp > 0 ? scale_clamp * torch::tanh(raw / scale_clamp) : raw};
}

FlowResult AffineCouplingImpl::forward(const torch::Tensor& z) {
  const torch::Tensor z1 = z.slice(1, 0, d1), z2 = z.slice(1, d1);
  const auto [shift, log_scale] = shift_and_log_scale(z1);
  return {torch::cat({z1, z2 * log_scale.exp() + shift}, 1), log_scale.sum(1)};
}

FlowResult AffineCouplingImpl::inverse(const torch::Tensor& x) {
  const torch::Tensor x1 = x.slice(1, 0, d1), x2 = x.slice(1, d1);
  const auto [shift, log_scale] = shift_and_log_scale(x1);
  return {torch::cat({x1, (x2 - shift) * (-log_scale).exp()}, 1), -log_scale.sum(1)};
}

SwapImpl::SwapImpl(int64_t dim) : d1(dim / 2) {}

FlowResult SwapImpl::forward(const torch::Tensor& z) {
  return {torch::cat({z.slice(1, d1), z.slice(1, 0, d1)}, 1), torch::zeros({z.size(0)}, z.options())};
}

FlowResult SwapImpl::inverse(const torch::Tensor& x) {
  const int64_t d2 = x.size(1) - d1;
  return {torch::cat({x.slice(1, d2), x.slice(1, 0, d2)}, 1), torch::zeros({x.size(0)}, x.options())};
}

ActNormImpl::ActNormImpl(int64_t dim) {
  loc = register_parameter("loc", torch::zeros({dim}));
  log_scale = register_parameter("log_scale", torch::zeros({dim}));
  initialised = register_buffer("initialised", torch::zeros({1}));
}

FlowResult ActNormImpl::forward(const torch::Tensor& z) {
  return {z * log_scale.exp() + loc, log_scale.sum().expand({z.size(0)})};
}

FlowResult ActNormImpl::inverse(const torch::Tensor& x) {
  if (is_training() && initialised.item<double>() == 0.0) {
    torch::NoGradGuard no_grad;
    loc.copy_(x.mean(0));
    log_scale.copy_(x.std(0, /*unbiased=*/false).clamp_min(1e-6).log());
    initialised.fill_(1.0);
  }
  return {(x - loc) * (-log_scale).exp(), (-log_scale).sum().expand({x.size(0)})};
}

DiagonalGaussianImpl::DiagonalGaussianImpl(int64_t dim, bool trainable) {
  loc = register_parameter("loc", torch::zeros({dim}), trainable);
  log_scale = register_parameter("log_scale", torch::zeros({dim}), trainable);
}

torch::Tensor DiagonalGaussianImpl::log_prob(const torch::Tensor& z) {
  const torch::Tensor u = (z - loc) * (-log_scale).exp();
  const double log_2pi = std::log(2.0 * M_PI);
  return -0.5 * (u * u).sum(1) - log_scale.sum() - 0.5 * static_cast<double>(z.size(1)) * log_2pi;
}

torch::Tensor DiagonalGaussianImpl::sample(int64_t n) {
  return torch::randn({n, loc.size(0)}, loc.options()) * log_scale.exp() + loc;
}

ResampledGaussianImpl::ResampledGaussianImpl(int64_t d, int64_t t, double m, int64_t p)
    : dim(d), truncation(t), proposals(p), momentum(m) {
  const int64_t h = std::max<int64_t>(1, d / 2);
  acceptance_net = register_module("acceptance", torch::nn::Sequential(torch::nn::Linear(d, h), torch::nn::LeakyReLU(),
                                                                       torch::nn::Linear(h, h), torch::nn::LeakyReLU(),
                                                                       torch::nn::Linear(h, 1), torch::nn::Sigmoid()));
  normaliser = register_buffer("normaliser", -torch::ones({1}));
}

torch::Tensor ResampledGaussianImpl::acceptance(const torch::Tensor& z) { return acceptance_net->forward(z).squeeze(1); }

void ResampledGaussianImpl::estimate_normaliser(int64_t n_proposals) {
  torch::NoGradGuard no_grad;
  normaliser.copy_(acceptance(torch::randn({n_proposals, dim}, normaliser.options())).mean().reshape({1}));
}

torch::Tensor ResampledGaussianImpl::log_prob(const torch::Tensor& z) {
  torch::Tensor Z = normaliser;
  if (is_training() || normaliser.item<double>() < 0) {
    // Z from fresh proposals, blended into the running estimate; the value is the running
    // estimate, the gradient that of this batch's estimate (straight through).
    const torch::Tensor batch_Z = acceptance(torch::randn({proposals, dim}, z.options())).mean().reshape({1});
    {
      torch::NoGradGuard no_grad;
      normaliser.copy_(normaliser.item<double>() < 0 ? batch_Z : (1.0 - momentum) * normaliser + momentum * batch_Z);
    }
    Z = batch_Z - batch_Z.detach() + normaliser;
  }
  const torch::Tensor alpha = (1.0 - Z).pow(static_cast<double>(truncation - 1));
  const torch::Tensor log_gauss = -0.5 * (z * z).sum(1) - 0.5 * static_cast<double>(dim) * std::log(2.0 * M_PI);
  return torch::log((1.0 - alpha) * acceptance(z) / Z + alpha) + log_gauss;
}

torch::Tensor ResampledGaussianImpl::sample(int64_t n) {
  torch::NoGradGuard no_grad;
  torch::Tensor out = torch::empty({n, dim}, normaliser.options());
  torch::Tensor pending = torch::ones({n}, torch::kBool);
  for (int64_t t = 0; t < truncation && pending.any().item<bool>(); ++t) {
    const torch::Tensor proposal = torch::randn({n, dim}, normaliser.options());
    // The last proposal is taken as it is.
    const torch::Tensor accept = t + 1 == truncation ? torch::ones({n}, torch::kBool)
                                                      : torch::rand({n}, normaliser.options()) < acceptance(proposal);
    const torch::Tensor take = pending & accept;
    out.index_put_({take}, proposal.index({take}));
    pending = pending & ~take;
  }
  return out;
}

NormalizingFlowImpl::NormalizingFlowImpl(std::vector<FlowLayer> flow_layers, BaseDistribution base_distribution)
    : layers(std::move(flow_layers)), base(std::move(base_distribution)) {
  for (std::size_t i = 0; i < layers.size(); ++i) register_module("layer" + std::to_string(i), layers[i]);
  register_module("base", base);
}

FlowResult NormalizingFlowImpl::inverse(const torch::Tensor& x) {
  torch::Tensor z = x, log_det = torch::zeros({x.size(0)}, x.options());
  for (auto it = layers.rbegin(); it != layers.rend(); ++it) {
    auto [next, ld] = (*it)->inverse(z);
    z = next;
    log_det = log_det + ld;
  }
  return {z, log_det};
}

FlowResult NormalizingFlowImpl::forward(const torch::Tensor& z) {
  torch::Tensor x = z, log_det = torch::zeros({z.size(0)}, z.options());
  for (auto& layer : layers) {
    auto [next, ld] = layer->forward(x);
    x = next;
    log_det = log_det + ld;
  }
  return {x, log_det};
}

LogLikelihood NormalizingFlowImpl::log_likelihood(const torch::Tensor& x) {
  auto [z, log_det] = inverse(x);
  const torch::Tensor base_term = base->log_prob(z);
  return {base_term + log_det, base_term, log_det, z};
}

torch::Tensor NormalizingFlowImpl::sample(int64_t n) { return forward(base->sample(n)).first; }

NormalizingFlow make_real_nvp(int64_t dim, int64_t n_blocks, int64_t hidden, bool act_norm, double scale_clamp,
                              BaseDistribution base) {
  std::vector<FlowLayer> layers;
  for (int64_t b = 0; b < n_blocks; ++b) {
    if (act_norm) layers.push_back(as<FlowLayer>(ActNorm(dim)));
    layers.push_back(as<FlowLayer>(AffineCoupling(dim, hidden, scale_clamp)));
    layers.push_back(as<FlowLayer>(Swap(dim)));
  }
  if (base.is_empty()) base = as<BaseDistribution>(DiagonalGaussian(dim));
  return NormalizingFlow(std::move(layers), std::move(base));
}

}  // namespace feasiflow::flow
