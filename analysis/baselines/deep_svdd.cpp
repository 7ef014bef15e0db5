#include "analysis/baselines/deep_svdd.h"

#include <torch/torch.h>

#include <stdexcept>

#include "common/internal/scoped_torch_seed.h"

namespace feasiflow::analysis {

struct DeepSvdd::Network {
  torch::nn::Sequential layers{nullptr};
  torch::Tensor centre;  // [output]
};

namespace {

torch::Tensor as_tensor(const Eigen::MatrixXd& x) {
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = x.cast<float>();
  return torch::from_blob(const_cast<float*>(rows.data()), {rows.rows(), rows.cols()}, torch::kFloat32).clone();
}

}  // namespace

DeepSvdd DeepSvdd::fit(const Eigen::MatrixXd& train, const DeepSvddOptions& options) {
  if (train.rows() < 2) throw std::invalid_argument("Deep SVDD: needs at least two training vectors");
  if (options.hidden < 1 || options.output < 1 || options.epochs < 1 || options.batch_size < 1) {
    throw std::invalid_argument("Deep SVDD: widths, epochs and batch size must be positive");
  }
  const common::ScopedTorchSeed seeded(options.seed);
  DeepSvdd model;
  model.standardiser_ = common::ColumnStandardiser::fit(train);
  const torch::Tensor x = as_tensor(model.standardiser_.apply(train));
  model.network_ = std::make_shared<Network>();
  Network& net = *model.network_;
  const auto d = static_cast<int64_t>(train.cols());
  net.layers = torch::nn::Sequential(torch::nn::Linear(torch::nn::LinearOptions(d, options.hidden).bias(false)),
                                     torch::nn::LeakyReLU(torch::nn::LeakyReLUOptions().negative_slope(0.1)),
                                     torch::nn::Linear(torch::nn::LinearOptions(options.hidden, options.output).bias(false)));
  {
    torch::NoGradGuard no_grad;
    net.centre = net.layers->forward(x).mean(0);
    // A centre coordinate at 0 is one the network reaches trivially by zero weights: kept off it.
    const torch::Tensor small = net.centre.abs() < 0.1;
    net.centre = torch::where(small, torch::where(net.centre < 0, torch::full_like(net.centre, -0.1), torch::full_like(net.centre, 0.1)), net.centre);
  }
  torch::optim::Adam optimiser(net.layers->parameters(), torch::optim::AdamOptions(options.learning_rate).weight_decay(options.weight_decay));
  const int64_t n = x.size(0);
  for (int epoch = 0; epoch < options.epochs; ++epoch) {
    const torch::Tensor order = torch::randperm(n, torch::kLong);
    for (int64_t begin = 0; begin < n; begin += options.batch_size) {
      const torch::Tensor batch = x.index_select(0, order.slice(0, begin, std::min(n, begin + options.batch_size)));
      const torch::Tensor loss = (net.layers->forward(batch) - net.centre).pow(2).sum(1).mean();
      optimiser.zero_grad();
      loss.backward();
      optimiser.step();
    }
  }
  model.train_objective_ = -model.score(train).mean();
  return model;
}

Eigen::VectorXd DeepSvdd::score(const Eigen::MatrixXd& x) const {
  torch::NoGradGuard no_grad;
  const torch::Tensor distance = (network_->layers->forward(as_tensor(standardiser_.apply(x))) - network_->centre).pow(2).sum(1).to(torch::kFloat64);
  Eigen::VectorXd out(x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i) out(i) = -distance[i].item<double>();
  return out;
}

}  // namespace feasiflow::analysis
