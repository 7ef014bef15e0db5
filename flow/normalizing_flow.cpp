#include "flow/normalizing_flow.h"

#include <cmath>
#include <stdexcept>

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

StandardiseImpl::StandardiseImpl(torch::Tensor m, torch::Tensor s) : mean(std::move(m)), std(std::move(s)) {}

FlowResult StandardiseImpl::forward(const torch::Tensor& z) {
  return {z * std + mean, std.log().sum().expand({z.size(0)})};
}

FlowResult StandardiseImpl::inverse(const torch::Tensor& x) {
  return {(x - mean) / std, -std.log().sum().expand({x.size(0)})};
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
  for (std::size_t i = 0; i < layers.size(); ++i) {
    if (!layers[i]->parameters().empty() || !layers[i]->buffers().empty()) register_module("layer" + std::to_string(i), layers[i]);
  }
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
                              BaseDistribution base, Standardise input_standardisation) {
  std::vector<FlowLayer> layers;
  for (int64_t b = 0; b < n_blocks; ++b) {
    if (act_norm) layers.push_back(as<FlowLayer>(ActNorm(dim)));
    layers.push_back(as<FlowLayer>(AffineCoupling(dim, hidden, scale_clamp)));
    layers.push_back(as<FlowLayer>(Swap(dim)));
  }
  if (!input_standardisation.is_empty()) layers.push_back(as<FlowLayer>(input_standardisation));
  if (base.is_empty()) base = as<BaseDistribution>(DiagonalGaussian(dim));
  return NormalizingFlow(std::move(layers), std::move(base));
}

namespace {

// Row r of the fused last coupling layer (shifts, then log-scales) is row interleaved_row(r, d2)
// of the module's (shift and log-scale interleaved).
int interleaved_row(int r, int d2) { return r < d2 ? 2 * r : 2 * (r - d2) + 1; }

std::vector<float> values(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kFloat32).contiguous();
  return {c.data_ptr<float>(), c.data_ptr<float>() + c.numel()};
}

FusedLinear fuse_linear(const torch::nn::Module& module) {
  const auto* linear = dynamic_cast<const torch::nn::LinearImpl*>(&module);
  if (!linear) throw std::logic_error("fused flow: expected a linear layer");
  FusedLinear l;
  l.out = static_cast<int>(linear->weight.size(0));
  l.in = static_cast<int>(linear->weight.size(1));
  l.weight_t = values(linear->weight.t());
  l.bias = values(linear->bias);
  return l;
}

// The linear layers of an MLP (a Sequential of Linear and activation modules), in order.
std::vector<FusedLinear> fuse_mlp(const torch::nn::Sequential& mlp) {
  std::vector<FusedLinear> out;
  for (const auto& m : mlp->children()) {
    if (dynamic_cast<const torch::nn::LinearImpl*>(m.get())) out.push_back(fuse_linear(*m));
  }
  if (out.size() != 3) throw std::logic_error("fused flow: expected an MLP of three linear layers");
  return out;
}

}  // namespace

FusedFlowWeights fuse(const NormalizingFlow& flow) {
  FusedFlowWeights w;
  for (const FlowLayer& layer : flow->layers) {
    FusedLayer f;
    if (const auto* coupling = dynamic_cast<const AffineCouplingImpl*>(layer.get())) {
      f.kind = FusedLayer::Kind::affine_coupling;
      f.passive = static_cast<int>(coupling->d1);
      f.scale_clamp = static_cast<float>(coupling->scale_clamp);
      const std::vector<FusedLinear> mlp = fuse_mlp(coupling->mlp);
      f.mlp[0] = mlp[0];
      f.mlp[1] = mlp[1];
      // Interleaved (shift, log-scale) outputs → all shifts, then all log-scales (see shift_row).
      FusedLinear last = mlp[2];
      const int d2 = last.out / 2;
      for (int r = 0; r < last.out; ++r) {
        const int from = interleaved_row(r, d2);
        for (int k = 0; k < last.in; ++k) {
          last.weight_t[static_cast<std::size_t>(k) * last.out + r] = mlp[2].weight_t[static_cast<std::size_t>(k) * last.out + from];
        }
        last.bias[r] = mlp[2].bias[from];
      }
      f.mlp[2] = last;
    } else if (const auto* swap = dynamic_cast<const SwapImpl*>(layer.get())) {
      f.kind = FusedLayer::Kind::swap;
      f.passive = static_cast<int>(swap->d1);
    } else if (const auto* act_norm = dynamic_cast<const ActNormImpl*>(layer.get())) {
      f.kind = FusedLayer::Kind::act_norm;
      f.loc = values(act_norm->loc);
      f.log_scale = values(act_norm->log_scale);
    } else if (const auto* standardise = dynamic_cast<const StandardiseImpl*>(layer.get())) {
      f.kind = FusedLayer::Kind::standardise;
      f.loc = values(standardise->mean);
      f.log_scale = values(standardise->std.log());
    } else {
      throw std::logic_error("fused flow: unknown layer type");
    }
    w.layers.push_back(std::move(f));
  }
  if (const auto* gaussian = dynamic_cast<const DiagonalGaussianImpl*>(flow->base.get())) {
    w.dim = static_cast<int>(gaussian->loc.size(0));
    w.base = FusedFlowWeights::Base::gaussian;
    w.base_loc = values(gaussian->loc);
    w.base_log_scale = values(gaussian->log_scale);
  } else if (const auto* resampled = dynamic_cast<const ResampledGaussianImpl*>(flow->base.get())) {
    w.dim = static_cast<int>(resampled->dim);
    w.base = FusedFlowWeights::Base::resampled;
    const std::vector<FusedLinear> mlp = fuse_mlp(resampled->acceptance_net);
    std::copy(mlp.begin(), mlp.end(), w.acceptance);
    w.normaliser = resampled->normaliser.item<double>();
    w.truncation = static_cast<int>(resampled->truncation);
  } else {
    throw std::logic_error("fused flow: unknown base distribution");
  }
  return w;
}


void unfuse_layers(const FusedFlowWeights& weights, NormalizingFlow& flow) {
  torch::NoGradGuard no_grad;
  auto set = [](torch::Tensor& target, const std::vector<float>& v) {
    target.copy_(torch::from_blob(const_cast<float*>(v.data()), target.sizes(), torch::kFloat32).to(target.dtype()));
  };
  if (weights.layers.size() != flow->layers.size()) throw std::logic_error("fused flow: layer counts differ");
  for (std::size_t i = 0; i < flow->layers.size(); ++i) {
    const FusedLayer& f = weights.layers[i];
    if (auto* coupling = dynamic_cast<AffineCouplingImpl*>(flow->layers[i].get())) {
      std::vector<torch::nn::LinearImpl*> linears;
      for (const auto& m : coupling->mlp->children()) {
        if (auto* l = dynamic_cast<torch::nn::LinearImpl*>(m.get())) linears.push_back(l);
      }
      for (int j = 0; j < 3; ++j) {
        const FusedLinear& l = f.mlp[j];
        // weight_t is [in][out]: the module's weight [out][in] is its transpose.
        std::vector<float> weight(l.weight_t.size()), bias = l.bias;
        for (int o = 0; o < l.out; ++o) {
          const int row = j == 2 ? interleaved_row(o, l.out / 2) : o;
          for (int k = 0; k < l.in; ++k) weight[static_cast<std::size_t>(row) * l.in + k] = l.weight_t[static_cast<std::size_t>(k) * l.out + o];
          bias[static_cast<std::size_t>(row)] = l.bias[static_cast<std::size_t>(o)];
        }
        set(linears[static_cast<std::size_t>(j)]->weight, weight);
        set(linears[static_cast<std::size_t>(j)]->bias, bias);
      }
    } else if (auto* act_norm = dynamic_cast<ActNormImpl*>(flow->layers[i].get())) {
      set(act_norm->loc, f.loc);
      set(act_norm->log_scale, f.log_scale);
    }
  }
}

}  // namespace feasiflow::flow
