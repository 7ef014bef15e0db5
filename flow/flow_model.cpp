#include "flow/flow_model.h"

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "common/atomic_file.h"
#include "common/column_standardiser.h"
#include "common/distributed/training_group.h"
#include "common/early_stopping.h"
#include "common/input_error.h"
#include "common/internal/scoped_torch_seed.h"
#include "common/json_file.h"
#include "common/limits.h"
#include "flow/fused_flow.h"
#include "flow/normalizing_flow.h"

namespace feasiflow::flow {

namespace {

constexpr const char* kFormat = "feasiflow-flow";
constexpr int kFormatVersion = 1;
// Proposals for the resampled base's normaliser Z at evaluation (its Monte Carlo error ≈ 0.3 %).
constexpr int64_t kNormaliserProposals = 100000;

torch::Tensor to_tensor(const Eigen::MatrixXd& x) {
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> f = x.cast<float>();
  return torch::from_blob(const_cast<float*>(f.data()), {f.rows(), f.cols()}, torch::kFloat32).clone();
}

Eigen::MatrixXd to_matrix(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kFloat64).contiguous();
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(c.data_ptr<double>(), c.size(0),
                                                                                                   c.size(1));
}

Eigen::VectorXd to_vector(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kFloat64).contiguous();
  return Eigen::Map<const Eigen::VectorXd>(c.data_ptr<double>(), c.size(0));
}

nlohmann::json config_to_json(const FlowConfig& c) {
  return {{"dim", c.dim},           {"blocks", c.blocks},           {"hidden", c.hidden},
          {"base", to_string(c.base)},         {"act_norm", c.act_norm},       {"scale_clamp", c.scale_clamp},
          {"truncation", c.truncation}, {"momentum", c.momentum},   {"standardise_input", c.standardise_input}};
}

FlowConfig config_from_json(const nlohmann::json& j) {
  FlowConfig c;
  c.dim = j.at("dim").get<int>();
  c.blocks = j.at("blocks").get<int>();
  c.hidden = j.at("hidden").get<int>();
  c.base = flow_base_from_string(j.at("base").get<std::string>());
  c.act_norm = j.at("act_norm").get<bool>();
  c.scale_clamp = j.at("scale_clamp").get<double>();
  c.truncation = j.at("truncation").get<int>();
  c.momentum = j.at("momentum").get<double>();
  // Flows saved before standardisation existed model their input as it is.
  c.standardise_input = j.value("standardise_input", false);
  return c;
}

// Bounds far above any flow worth training (the paper's largest has 749 blocks of 94 values), so
// that a config asking for 10^9 blocks is refused instead of allocating until the machine dies
// (the block count's bound is the flow_blocks limit).
void check_config(const FlowConfig& c) {
  if (c.dim < 2 || c.dim > 4096) throw common::InputError("flow config", "dim", "must be in [2, 4096]");
  if (c.blocks < 1) throw common::InputError("flow config", "blocks", "must be at least 1");
  common::check_limit("flow_blocks", c.blocks, "flow config", "blocks", "the flow's block count");
  if (c.hidden < 1 || c.hidden > 4096) throw common::InputError("flow config", "hidden", "must be in [1, 4096]");
  if (c.truncation < 1 || c.truncation > 1000000) throw common::InputError("flow config", "truncation", "must be in [1, 1000000]");
}

// The flow of config c; with c.standardise_input its last layer standardises by mean and std
// (rows [d]).
NormalizingFlow build(const FlowConfig& c, const Eigen::RowVectorXd& mean, const Eigen::RowVectorXd& std) {
  BaseDistribution base = c.base == FlowBase::resampled ? as<BaseDistribution>(ResampledGaussian(c.dim, c.truncation, c.momentum))
                                                : as<BaseDistribution>(DiagonalGaussian(c.dim));
  Standardise standardise{nullptr};
  if (c.standardise_input) standardise = Standardise(to_tensor(mean).reshape({c.dim}), to_tensor(std).reshape({c.dim}));
  return make_real_nvp(c.dim, c.blocks, c.hidden, c.act_norm, c.scale_clamp, base, standardise);
}

// Per-coordinate mean and standard deviation of the training rows (common::ColumnStandardiser's rule).
std::pair<Eigen::RowVectorXd, Eigen::RowVectorXd> standardisation_of(const Eigen::MatrixXd& train) {
  const common::ColumnStandardiser s = common::ColumnStandardiser::fit(train);
  return {s.mean, s.std_dev};
}

// Whether every gradient the optimiser holds is finite (one reduction, one read back).
bool gradients_are_finite(const torch::optim::Optimizer& optimiser) {
  std::vector<torch::Tensor> finite;
  for (const auto& group : optimiser.param_groups()) {
    for (const auto& p : group.params()) {
      if (p.grad().defined()) finite.push_back(torch::isfinite(p.grad()).all());
    }
  }
  return finite.empty() || torch::stack(finite).all().item<bool>();
}

void check_input(const Eigen::MatrixXd& x, int dim, const char* what) {
  if (x.cols() != dim) {
    throw std::invalid_argument(std::string("flow: ") + what + " has " + std::to_string(x.cols()) + " columns, the flow models " +
                                std::to_string(dim));
  }
}

}  // namespace

std::string to_string(FlowBase base) { return base == FlowBase::resampled ? "resampled" : "gaussian"; }

FlowBase flow_base_from_string(const std::string& name) {
  if (name == "gaussian") return FlowBase::gaussian;
  if (name == "resampled") return FlowBase::resampled;
  throw std::invalid_argument("flow: base must be gaussian or resampled");
}

struct FlowModel::Impl {
  FlowConfig config;
  mutable NormalizingFlow flow{nullptr};  // forward() is not const in LibTorch
  std::unique_ptr<FusedFlow> fused;
  nlohmann::json training = nlohmann::json::object(), metadata = nlohmann::json::object();
  // The input standardisation, the flow's last layer (identity unless config.standardise_input).
  Eigen::RowVectorXd input_mean, input_std;

  void set_identity_standardisation() {
    input_mean = Eigen::RowVectorXd::Zero(config.dim);
    input_std = Eigen::RowVectorXd::Ones(config.dim);
  }

  // Ready for evaluation: eval mode, the resampled base's normaliser estimated, the fused weights
  // extracted.
  void finalise() {
    flow->eval();
    if (auto* resampled = dynamic_cast<ResampledGaussianImpl*>(flow->base.get())) {
      if (resampled->normaliser.item<double>() < 0) resampled->estimate_normaliser(kNormaliserProposals);
    }
    fused = std::make_unique<FusedFlow>(fuse(flow));
  }

  LogLikelihood torch_log_likelihood(const torch::Tensor& x) const {
    torch::NoGradGuard no_grad;
    return flow->log_likelihood(x);
  }
};

FlowModel::FlowModel() : impl_(std::make_unique<Impl>()) {}
FlowModel::~FlowModel() = default;
FlowModel::FlowModel(FlowModel&&) noexcept = default;
FlowModel& FlowModel::operator=(FlowModel&&) noexcept = default;

const FlowConfig& FlowModel::config() const { return impl_->config; }
const nlohmann::json& FlowModel::training() const { return impl_->training; }
nlohmann::json& FlowModel::metadata() { return impl_->metadata; }
const nlohmann::json& FlowModel::metadata() const { return impl_->metadata; }

std::int64_t FlowModel::parameter_count() const {
  std::int64_t n = 0;
  for (const auto& p : impl_->flow->parameters()) n += p.numel();
  return n;
}

FlowModel FlowModel::create(const FlowConfig& config, std::uint64_t seed) {
  check_config(config);
  const common::ScopedTorchSeed seeded(seed);
  FlowModel model;
  Impl& m = *model.impl_;
  m.config = config;
  m.set_identity_standardisation();
  m.flow = build(config, m.input_mean, m.input_std);
  m.finalise();
  return model;
}

FlowModel FlowModel::train(const Eigen::MatrixXd& train, const Eigen::MatrixXd& val, const FlowConfig& config,
                           const FlowTrainingOptions& options) {
  check_config(config);
  if (train.rows() == 0) throw std::invalid_argument("flow: no training vectors");
  check_input(train, config.dim, "the training set");
  if (val.rows() > 0) check_input(val, config.dim, "the validation set");
  if (options.batch_size < 1 || options.epochs < 1) throw std::invalid_argument("flow: batch size and epochs must be positive");
  const common::ScopedTorchSeed seeded(options.seed);
  FlowModel model;
  Impl& m = *model.impl_;
  m.config = config;
  if (config.standardise_input) {
    std::tie(m.input_mean, m.input_std) = standardisation_of(train);
  } else {
    m.set_identity_standardisation();
  }
  m.flow = build(config, m.input_mean, m.input_std);
  const common::TrainingGroup alone;
  const common::TrainingGroup& group = options.group != nullptr ? *options.group : alone;
  group.broadcast_parameters(m.flow->parameters());  // one start for all (the seed gives it too)
  const torch::Tensor x_train = to_tensor(train), x_val = val.rows() > 0 ? to_tensor(val) : x_train;
  const int64_t n = x_train.size(0), batch = options.batch_size;
  const torch::Tensor train_std = x_train.std(0, /*unbiased=*/false);
  std::unique_ptr<FusedFlowTrainer> fused_trainer;
  if (options.fused_training && config.act_norm) {
    // ActNorm initialises itself from the first batch it sees in training, through the modules.
    torch::NoGradGuard no_grad;
    m.flow->train();
    m.flow->inverse(x_train.slice(0, 0, std::min(n, batch)));
  }
  if (options.fused_training) fused_trainer = std::make_unique<FusedFlowTrainer>(fuse(m.flow), options.learning_rate);
  torch::optim::Adam optimiser(options.fused_training ? m.flow->base->parameters() : m.flow->parameters(),
                               torch::optim::AdamOptions(options.learning_rate));
  // The base term of a fused step: log p(z) and ∂(−Σ log q / loss_rows)/∂z by autograd, the
  // base's own gradients left for the optimiser.
  const FusedFlowTrainer::BaseTerm base_term = [&](const float* z, int rows, int loss_rows, float* log_prob, float* dloss_dz) {
    optimiser.zero_grad();
    const torch::Tensor zt = torch::from_blob(const_cast<float*>(z), {rows, config.dim}, torch::kFloat32).clone().requires_grad_(true);
    const torch::Tensor lp = m.flow->base->log_prob(zt);
    (-lp.sum() / loss_rows).backward();
    const torch::Tensor lp_values = lp.detach().contiguous(), grad = zt.grad().contiguous();
    std::copy_n(lp_values.data_ptr<float>(), rows, log_prob);
    std::copy_n(grad.data_ptr<float>(), static_cast<int64_t>(rows) * config.dim, dloss_dz);
  };
  auto* resampled = dynamic_cast<ResampledGaussianImpl*>(m.flow->base.get());
  const double bits = std::log2(std::exp(1.0)) / config.dim;

  std::stringstream best_weights;
  int best_epoch = 0, diverged_epoch = 0;
  nlohmann::json history = nlohmann::json::array();
  FlowEpochReport report;
  std::chrono::steady_clock::time_point start;
  bool val_finite = false;
  auto train_epoch = [&](int epoch) -> std::optional<double> {
    start = std::chrono::steady_clock::now();
    m.flow->train();
    const torch::Tensor order = torch::randperm(n, torch::kInt64);
    double nll_sum = 0.0;
    int64_t finite_steps = 0;
    report = FlowEpochReport{};
    report.epoch = epoch;
    for (int64_t begin = 0; begin < n; begin += batch) {
      torch::Tensor x = x_train.index_select(0, order.slice(0, begin, std::min(n, begin + batch)));
      if (options.input_noise > 0) x = x + options.input_noise * train_std * torch::randn_like(x);
      // In a group each process takes its share of the batch (the whole batch drawn alike by all,
      // noise included, so that every random stream stays in step).
      const int64_t rows = x.size(0);
      if (!fused_trainer && config.act_norm && begin == 0 && epoch == 1) {
        // ActNorm initialises itself from the first batch it sees: the whole batch, on every process.
        torch::NoGradGuard no_grad;
        m.flow->inverse(x);
      }
      const auto [share_begin, share_end] = group.share(static_cast<std::size_t>(rows));
      x = x.slice(0, static_cast<int64_t>(share_begin), static_cast<int64_t>(share_end)).contiguous();
      double value = 0.0;
      torch::Tensor loss;
      if (fused_trainer) {
        value = fused_trainer->compute_gradients(x.data_ptr<float>(), static_cast<int>(x.size(0)), base_term, static_cast<int>(rows));
      } else {
        optimiser.zero_grad();
        loss = -m.flow->log_likelihood(x).log_q.sum() / rows;
        value = loss.item<double>();
      }
      value = group.sum({value})[0];  // the whole batch's loss: every process skips or steps alike
      if (!std::isfinite(value)) {
        ++report.skipped_steps;
        continue;
      }
      if (!fused_trainer) loss.backward();
      if (group.size() > 1) {
        if (fused_trainer) fused_trainer->all_reduce_gradients([&](float* v, std::size_t count) { group.sum_in_place(v, count); });
        group.sum_gradients(fused_trainer ? m.flow->base->parameters() : m.flow->parameters());
      }
      // A finite loss whose backward pass overflowed: no update, as for a non-finite loss.
      if ((fused_trainer && !fused_trainer->gradients_are_finite()) || !gradients_are_finite(optimiser)) {
        ++report.skipped_steps;
        continue;
      }
      if (fused_trainer) fused_trainer->apply_adam();
      optimiser.step();
      nll_sum += value;
      ++finite_steps;
    }
    if (finite_steps == 0) {
      // Every step of the epoch non-finite: training cannot recover (no step updates the
      // weights), so it stops and the best epoch so far is kept.
      if (best_epoch == 0) throw std::runtime_error("flow training diverged: no finite loss in epoch " + std::to_string(epoch));
      diverged_epoch = epoch;
      return std::nullopt;
    }
    report.step_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() /
                          static_cast<double>(finite_steps + report.skipped_steps);
    report.train_nll = nll_sum / static_cast<double>(finite_steps);
    report.train_bits_per_dim = report.train_nll * bits;

    if (fused_trainer) unfuse_layers(fused_trainer->weights(), m.flow);
    m.flow->eval();
    if (resampled) resampled->estimate_normaliser(kNormaliserProposals);
    const Eigen::VectorXd val_log_q = to_vector(m.torch_log_likelihood(x_val).log_q);
    val_finite = val_log_q.allFinite();
    if (!val_finite) {
      report.val_score = -std::numeric_limits<double>::infinity();
    } else if (options.validation_score) {
      report.val_score = options.validation_score(val_log_q);
    } else {
      report.val_score = val_log_q.mean();
    }
    // Rank 0's score for all, so that early stopping stops every process alike (with other
    // thread counts their validation passes may round differently).
    if (group.size() > 1) report.val_score = group.sum({group.rank() == 0 ? report.val_score : 0.0})[0];
    return report.val_score;
  };
  auto epoch_done = [&](int epoch, double, bool best) {
    report.best = best;
    if (best) {
      best_epoch = epoch;
      best_weights.str("");
      torch::save(m.flow, best_weights);
    }
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    history.push_back({{"epoch", epoch}, {"train_nll", report.train_nll}, {"train_bits_per_dim", report.train_bits_per_dim},
                       {"val_score", val_finite ? nlohmann::json(report.val_score) : nlohmann::json("non-finite log q")},
                       {"skipped_steps", report.skipped_steps}, {"seconds", report.seconds}});
    if (options.on_epoch) options.on_epoch(report);
  };
  const common::EarlyStoppingResult stopped = common::train_with_early_stopping(options.epochs, options.patience, train_epoch, epoch_done);
  if (best_epoch == 0) throw std::runtime_error("flow training: the validation log q was never finite");
  torch::load(m.flow, best_weights);
  m.training = {{"best_epoch", best_epoch},
                {"val_score", stopped.best_score},
                {"val_score_kind", options.validation_score ? "caller's (e.g. AUROC)" : "mean log-likelihood"},
                {"epochs_run", stopped.epochs_run},
                {"diverged_in_epoch", diverged_epoch > 0 ? nlohmann::json(diverged_epoch) : nlohmann::json()},
                {"seed", options.seed},
                {"learning_rate", options.learning_rate},
                {"batch_size", options.batch_size},
                {"trainer", options.fused_training ? "fused" : "libtorch"},
                {"input_noise", options.input_noise},
                {"train_vectors", train.rows()},
                {"val_vectors", val.rows()},
                {"history", history}};
  m.finalise();
  return model;
}

FlowScores FlowModel::score(const Eigen::MatrixXd& x) const {
  check_input(x, impl_->config.dim, "the input");
  const int64_t n = x.rows(), d = x.cols();
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> xf = x.cast<float>();
  Eigen::VectorXf log_q(n), base(n), log_det(n);
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> latent(n, d);
  impl_->fused->log_likelihood(xf.data(), n, log_q.data(), base.data(), log_det.data(), latent.data());
  return {log_q.cast<double>(), base.cast<double>(), log_det.cast<double>(), latent.cast<double>()};
}

void FlowModel::set_inference_precision(WeightPrecision precision) {
  impl_->fused = std::make_unique<FusedFlow>(fuse(impl_->flow), precision);
}

WeightPrecision FlowModel::inference_precision() const { return impl_->fused->precision(); }

FlowScores FlowModel::score_with_torch(const Eigen::MatrixXd& x) const {
  check_input(x, impl_->config.dim, "the input");
  const LogLikelihood l = impl_->torch_log_likelihood(to_tensor(x));
  return {to_vector(l.log_q), to_vector(l.base), to_vector(l.log_det), to_matrix(l.latent)};
}

Eigen::MatrixXd FlowModel::log_q_gradient(const Eigen::MatrixXd& x) const {
  check_input(x, impl_->config.dim, "the input");
  const torch::Tensor t = to_tensor(x).requires_grad_(true);
  const torch::Tensor log_q = impl_->flow->log_likelihood(t).log_q;
  return to_matrix(torch::autograd::grad({log_q.sum()}, {t})[0]);
}

Eigen::MatrixXd FlowModel::sample(int n, std::uint64_t seed) const {
  torch::NoGradGuard no_grad;
  const common::ScopedTorchSeed seeded(seed);
  return to_matrix(impl_->flow->sample(n));
}

void FlowModel::save(const std::filesystem::path& folder) const {
  std::filesystem::create_directories(folder);
  const nlohmann::json doc = {{"format", kFormat},
                              {"format_version", kFormatVersion},
                              {"config", config_to_json(impl_->config)},
                              {"parameters", parameter_count()},
                              {"input_standardisation", {{"mean", std::vector<double>(impl_->input_mean.data(), impl_->input_mean.data() + impl_->input_mean.size())},
                                                         {"std", std::vector<double>(impl_->input_std.data(), impl_->input_std.data() + impl_->input_std.size())}}},
                              {"training", impl_->training},
                              {"metadata", impl_->metadata},
                              {"versions", {{"libtorch", TORCH_VERSION}}}};
  std::stringstream weights;
  torch::save(impl_->flow, weights);
  common::write_file_atomically(folder / "flow.pt", weights.str());
  common::write_file_atomically(folder / "flow.json", doc.dump(2) + "\n");
}

FlowModel FlowModel::load(const std::filesystem::path& folder) {
  const std::string file = (folder / "flow.json").string();
  const nlohmann::json doc = common::read_versioned_json_file(file, "a flow model", kFormat, kFormatVersion);
  FlowModel model;
  Impl& m = *model.impl_;
  try {
    m.config = config_from_json(doc.at("config"));
    check_config(m.config);
  } catch (const common::InputError& e) {
    throw common::InputError(file, "config." + e.field(), e.message());
  } catch (const std::exception& e) {
    throw common::InputError(file, "config", e.what());
  }
  m.training = doc.value("training", nlohmann::json::object());
  m.metadata = doc.value("metadata", nlohmann::json::object());
  m.set_identity_standardisation();
  if (m.config.standardise_input) {
    try {
      const auto mean = doc.at("input_standardisation").at("mean").get<std::vector<double>>();
      const auto sd = doc.at("input_standardisation").at("std").get<std::vector<double>>();
      if (static_cast<int>(mean.size()) != m.config.dim || static_cast<int>(sd.size()) != m.config.dim) {
        throw std::invalid_argument("one mean and one std per input coordinate");
      }
      for (int c = 0; c < m.config.dim; ++c) {
        if (!std::isfinite(mean[c]) || !(sd[c] > 0) || !std::isfinite(sd[c])) throw std::invalid_argument("non-finite or non-positive value");
        m.input_mean(c) = mean[c];
        m.input_std(c) = sd[c];
      }
    } catch (const std::exception& e) {
      throw common::InputError(file, "input_standardisation", e.what());
    }
  }
  m.flow = build(m.config, m.input_mean, m.input_std);
  try {
    torch::load(m.flow, (folder / "flow.pt").string());
  } catch (const c10::Error&) {
    throw common::InputError((folder / "flow.pt").string(), "", "cannot load weights (do they match flow.json's config?)");
  }
  m.finalise();
  return model;
}

}  // namespace feasiflow::flow
