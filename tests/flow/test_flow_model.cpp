#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <random>

#include "common/input_error.h"
#include "flow/flow_model.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using flow::FlowConfig;
using flow::FlowModel;

// Rows from a correlated, shifted Gaussian in d dimensions.
Eigen::MatrixXd correlated_gaussian(int n, int d, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd mix = Eigen::MatrixXd::Identity(d, d);
  for (int i = 1; i < d; ++i) mix(i, i - 1) = 0.8;
  Eigen::MatrixXd x(n, d);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < d; ++c) x(r, c) = normal(rng);
  return (x * mix.transpose()).array() + 0.5;
}

// A trained-looking model: a short training run so that every weight is non-trivial.
FlowModel trained(const FlowConfig& config, int epochs = 3) {
  flow::FlowTrainingOptions options;
  options.epochs = epochs;
  options.learning_rate = 1e-3;
  return FlowModel::train(correlated_gaussian(256, config.dim, 1), correlated_gaussian(64, config.dim, 2), config, options);
}

FlowConfig small_config(const std::string& base, bool act_norm) {
  FlowConfig c;
  c.dim = 7;  // odd: the halves differ in size
  c.blocks = 6;
  c.hidden = 12;
  c.base = flow::flow_base_from_string(base);
  c.act_norm = act_norm;
  return c;
}

void expect_same_scores(const flow::FlowScores& a, const flow::FlowScores& b, double tolerance) {
  EXPECT_LT((a.log_q - b.log_q).cwiseAbs().maxCoeff(), tolerance);
  EXPECT_LT((a.base - b.base).cwiseAbs().maxCoeff(), tolerance);
  EXPECT_LT((a.log_det - b.log_det).cwiseAbs().maxCoeff(), tolerance);
  EXPECT_LT((a.latent - b.latent).cwiseAbs().maxCoeff(), tolerance);
}

// For both bases, with and without ActNorm: a flow of `config`'s shape trained for `epochs` scores 1
// sample (the single-vector path) and 150 (blocks of 64 with a padded remainder) on the fused path
// as LibTorch's modules do, log q within tolerance.
void expect_fused_path_equals_the_modules(int dim, int hidden, int epochs, double tolerance) {
  for (const std::string base : {"gaussian", "resampled"}) {
    for (const bool act_norm : {false, true}) {
      SCOPED_TRACE(base + (act_norm ? " with ActNorm" : ""));
      FlowConfig config = small_config(base, act_norm);
      config.dim = dim;
      config.hidden = hidden;
      const FlowModel model = trained(config, epochs);
      EXPECT_GT(model.score(correlated_gaussian(8, dim, 3)).log_det.cwiseAbs().maxCoeff(), 0.05) << "the couplings are still the identity";
      for (const int n : {1, 150}) {
        const Eigen::MatrixXd x = correlated_gaussian(n, dim, 3);
        expect_same_scores(model.score(x), model.score_with_torch(x), tolerance);
      }
    }
  }
}

TEST(FlowModel, FusedPathEqualsTheModules) { expect_fused_path_equals_the_modules(7, 12, 10, 2e-4); }

// Coupling MLPs wider than one tile of the fused weights (32 outputs), 70 wide: neither a multiple of
// 8 nor of 32, so that both the batched kernel's groups of 8 and the last, padded tile are used.
// log q of 75 coordinates: float32 sums in another order differ by some 1e-5; a weight read from the
// wrong place of a tile moves it by far more.
TEST(FlowModel, FusedPathEqualsTheModulesAcrossWeightTiles) { expect_fused_path_equals_the_modules(75, 70, 3, 1e-3); }

// 16-bit weights change log q by the rounding of each weight (relative 2⁻⁸ at most for bf16, 2⁻¹¹
// for fp16) carried through the layers: small, and on average smaller for fp16's three more bits.
TEST(FlowModel, SixteenBitWeightsChangeLogQOnlyInItsLastDigits) {
  for (const std::string base : {"gaussian", "resampled"}) {
    SCOPED_TRACE(base);
    FlowModel model = trained(small_config(base, false), 10);
    for (const int n : {1, 150}) {
      const Eigen::MatrixXd x = correlated_gaussian(n, 7, 3);
      const flow::FlowScores exact = model.score(x);
      model.set_inference_precision(flow::WeightPrecision::bfloat16);
      const flow::FlowScores bf16 = model.score(x);
      model.set_inference_precision(flow::WeightPrecision::float16);
      EXPECT_EQ(model.inference_precision(), flow::WeightPrecision::float16);
      const flow::FlowScores fp16 = model.score(x);
      model.set_inference_precision(flow::WeightPrecision::float32);
      const double bf16_error = (bf16.log_q - exact.log_q).cwiseAbs().maxCoeff(),
                   fp16_error = (fp16.log_q - exact.log_q).cwiseAbs().maxCoeff();
      EXPECT_GT(bf16_error, 0.0) << "the bf16 weights were not used";
      EXPECT_LT(bf16_error, 2e-2);
      EXPECT_GT(fp16_error, 0.0) << "the fp16 weights were not used";
      EXPECT_LT(fp16_error, 5e-3);
      if (n > 1) {
        EXPECT_LT((fp16.log_q - exact.log_q).cwiseAbs().mean(), (bf16.log_q - exact.log_q).cwiseAbs().mean());
      }
      EXPECT_LT((fp16.latent - exact.latent).cwiseAbs().maxCoeff(), 2e-3);
      EXPECT_EQ(model.score(x).log_q, exact.log_q) << "back to float32";
    }
  }
}

TEST(FlowModel, LogQIsBasePlusLogDet) {
  const FlowModel model = trained(small_config("resampled", false));
  const flow::FlowScores s = model.score(correlated_gaussian(20, 7, 4));
  EXPECT_LT((s.log_q - s.base - s.log_det).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(FlowModel, SaveAndLoadGiveIdenticalLogQ) {
  test::TemporaryFolder folder;
  for (const std::string base : {"gaussian", "resampled"}) {
    const FlowModel model = trained(small_config(base, true));
    model.save(folder.path() / base);
    const FlowModel loaded = FlowModel::load(folder.path() / base);
    const Eigen::MatrixXd x = correlated_gaussian(40, 7, 5);
    EXPECT_EQ(model.score(x).log_q, loaded.score(x).log_q) << base;
    EXPECT_EQ(flow::to_string(loaded.config().base), base);
    EXPECT_EQ(loaded.parameter_count(), model.parameter_count());
    EXPECT_EQ(loaded.training()["best_epoch"], model.training()["best_epoch"]);
  }
}

TEST(FlowModel, LoadRejectsAConfigThatDoesNotMatchTheWeights) {
  test::TemporaryFolder folder;
  trained(small_config("gaussian", false), 1).save(folder.path());
  const std::string json = test::read_text(folder.path() / "flow.json");
  const auto at = json.find("\"blocks\": 6");
  ASSERT_NE(at, std::string::npos);
  test::write_text(folder.path() / "flow.json", json.substr(0, at) + "\"blocks\": 7" + json.substr(at + 11));
  try {
    FlowModel::load(folder.path());
    FAIL() << "loaded weights of 6 blocks as 7";
  } catch (const common::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("flow.pt"), std::string::npos) << e.what();
  }
  test::write_text(folder.path() / "flow.json", "{\"format\": \"feasiflow-grace\"}");
  EXPECT_THROW(FlowModel::load(folder.path()), common::InputError);
}

TEST(FlowModel, GradientMatchesFiniteDifferences) {
  FlowConfig config = small_config("resampled", true);
  const FlowModel model = trained(config);
  const Eigen::MatrixXd x = correlated_gaussian(3, 7, 6);
  const Eigen::MatrixXd gradient = model.log_q_gradient(x);
  const double h = 1e-2;  // float32 weights: a step well above rounding
  for (int r = 0; r < x.rows(); ++r) {
    for (int c = 0; c < x.cols(); ++c) {
      Eigen::MatrixXd plus = x.row(r), minus = x.row(r);
      plus(0, c) += h;
      minus(0, c) -= h;
      const double numeric = (model.score_with_torch(plus).log_q(0) - model.score_with_torch(minus).log_q(0)) / (2 * h);
      EXPECT_NEAR(gradient(r, c), numeric, 2e-2 * std::max(1.0, std::abs(numeric))) << r << "," << c;
    }
  }
}

// Coordinates 300 and 0.01 wide around 1000 and −5: the standardisation's log-determinant must be
// in log q for the density to integrate to one in the input's own units.
TEST(FlowModel, StandardisationIsPartOfTheDensity) {
  const Eigen::RowVector2d scale(300.0, 0.01), shift(1000.0, -5.0);
  const auto data = [&](int n, std::uint64_t seed) {
    return Eigen::MatrixXd((correlated_gaussian(n, 2, seed).array().rowwise() * scale.array()).rowwise() + shift.array());
  };
  FlowConfig config;
  config.dim = 2;
  config.blocks = 4;
  config.hidden = 16;
  ASSERT_TRUE(config.standardise_input);
  flow::FlowTrainingOptions options;
  options.epochs = 20;
  options.learning_rate = 1e-3;
  const FlowModel model = FlowModel::train(data(1024, 11), data(256, 12), config, options);

  // Σ q · cell area over mean ± 8 std of each coordinate (the data's mean is shift + 0.5·scale,
  // its std (1, √1.64)·scale).
  const int cells = 400;
  const Eigen::RowVector2d centre = shift.array() + 0.5 * scale.array();
  const Eigen::RowVector2d half = 8.0 * Eigen::RowVector2d(1.0, std::sqrt(1.64)).array() * scale.array();
  Eigen::MatrixXd grid(cells * cells, 2);
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j)
      grid.row(i * cells + j) = centre.array() - half.array() + 2.0 * half.array() * Eigen::RowVector2d((i + 0.5) / cells, (j + 0.5) / cells).array();
  const double cell_area = (2.0 * half(0) / cells) * (2.0 * half(1) / cells);
  EXPECT_NEAR(model.score(grid).log_q.array().exp().sum() * cell_area, 1.0, 0.02);

  // ∂log q/∂x in the input's units, against central differences a hundredth of a std wide.
  const Eigen::MatrixXd x = data(3, 13);
  const Eigen::MatrixXd gradient = model.log_q_gradient(x);
  for (int r = 0; r < x.rows(); ++r) {
    for (int c = 0; c < 2; ++c) {
      const double h = 1e-2 * scale(c);
      Eigen::MatrixXd plus = x.row(r), minus = x.row(r);
      plus(0, c) += h;
      minus(0, c) -= h;
      const double numeric = (model.score_with_torch(plus).log_q(0) - model.score_with_torch(minus).log_q(0)) / (2 * h);
      EXPECT_NEAR(gradient(r, c), numeric, 2e-2 * std::max(std::abs(numeric), 1.0 / scale(c))) << r << "," << c;
    }
  }
  expect_same_scores(model.score(x), model.score_with_torch(x), 2e-4);

  // Samples come back in the input's units.
  const Eigen::MatrixXd samples = model.sample(4000, 14);
  const Eigen::RowVectorXd sample_mean = samples.colwise().mean();
  for (int c = 0; c < 2; ++c) EXPECT_NEAR(sample_mean(c), centre(c), 0.1 * scale(c)) << c;
}

TEST(FlowModel, StandardisationRoundTrips) {
  test::TemporaryFolder folder;
  const FlowModel model = trained(small_config("gaussian", false));
  model.save(folder.path());
  const Eigen::MatrixXd x = correlated_gaussian(40, 7, 5);
  EXPECT_EQ(model.score(x).log_q, FlowModel::load(folder.path()).score(x).log_q);
  auto doc = nlohmann::json::parse(test::read_text(folder.path() / "flow.json"));
  ASSERT_TRUE(doc["config"]["standardise_input"].get<bool>());
  // A flow saved before standardisation existed models its input as it is.
  auto old = doc;
  old["config"].erase("standardise_input");
  old.erase("input_standardisation");
  test::write_text(folder.path() / "flow.json", old.dump());
  EXPECT_FALSE(FlowModel::load(folder.path()).config().standardise_input);
  auto bad = doc;
  bad["input_standardisation"]["std"][3] = -1.0;
  test::write_text(folder.path() / "flow.json", bad.dump());
  try {
    FlowModel::load(folder.path());
    ADD_FAILURE() << "a negative std was accepted";
  } catch (const common::InputError& e) {
    EXPECT_EQ(e.field(), "input_standardisation");
  }
}

TEST(FlowModel, TrainingRaisesTheLikelihoodAndKeepsTheBestEpoch) {
  const FlowConfig config = small_config("gaussian", false);
  const Eigen::MatrixXd train = correlated_gaussian(512, 7, 7), val = correlated_gaussian(128, 7, 8);
  const FlowModel untrained = FlowModel::create(config, 1);
  std::vector<flow::FlowEpochReport> reports;
  flow::FlowTrainingOptions options;
  options.epochs = 30;
  options.learning_rate = 3e-3;
  options.on_epoch = [&](const flow::FlowEpochReport& r) { reports.push_back(r); };
  const FlowModel model = FlowModel::train(train, val, config, options);
  ASSERT_FALSE(reports.empty());
  EXPECT_LT(reports.back().train_nll, reports.front().train_nll - 1.0);
  EXPECT_NEAR(reports.front().train_bits_per_dim, reports.front().train_nll / std::log(2.0) / 7, 1e-9);
  EXPECT_GT(model.score(val).log_q.mean(), untrained.score(val).log_q.mean() + 1.0);
  // The kept epoch is the one with the best validation score, and its score is what it reported.
  double best = -1e300;
  int best_epoch = 0;
  for (const auto& r : reports) {
    if (r.val_score > best) best = r.val_score, best_epoch = r.epoch;
  }
  EXPECT_EQ(model.training()["best_epoch"].get<int>(), best_epoch);
  EXPECT_NEAR(model.score(val).log_q.mean(), best, 1e-3);
}

TEST(FlowModel, EarlyStoppingWaitsPatienceEpochs) {
  const FlowConfig config = small_config("gaussian", false);
  int epochs = 0;
  flow::FlowTrainingOptions options;
  options.epochs = 50;
  options.patience = 3;
  options.validation_score = [&](const Eigen::VectorXd&) { return epochs == 1 ? 1.0 : 0.0; };  // best at epoch 1
  options.on_epoch = [&](const flow::FlowEpochReport& r) { epochs = r.epoch + 1; };
  epochs = 1;
  const FlowModel model = FlowModel::train(correlated_gaussian(64, 7, 9), correlated_gaussian(16, 7, 10), config, options);
  EXPECT_EQ(epochs - 1, 4);  // epoch 1 best, then 3 without improvement
  EXPECT_EQ(model.training()["best_epoch"].get<int>(), 1);
}

// Training points on a line: without noise the density collapses onto it, and points a little off
// the line get a far lower log q than with training noise.
TEST(FlowModel, InputNoiseKeepsTheDensityFromCollapsing) {
  std::mt19937_64 rng(13);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd line(256, 2), off(64, 2);
  for (int r = 0; r < 256; ++r) line(r, 0) = line(r, 1) = normal(rng);
  for (int r = 0; r < 64; ++r) {
    off(r, 0) = normal(rng);
    off(r, 1) = off(r, 0) + 0.2;
  }
  FlowConfig config;
  config.dim = 2;
  config.blocks = 6;
  config.hidden = 16;
  // Raw inputs: there this flow's density collapses onto the line within 40 epochs (standardised,
  // it happens to keep an epoch that has not yet collapsed as its best).
  config.standardise_input = false;
  flow::FlowTrainingOptions options;
  options.epochs = 40;
  options.patience = 40;
  options.learning_rate = 3e-3;
  const FlowModel sharp = FlowModel::train(line, line, config, options);
  options.input_noise = 0.3;
  const FlowModel smooth = FlowModel::train(line, line, config, options);
  EXPECT_EQ(smooth.training()["input_noise"].get<double>(), 0.3);
  EXPECT_GT(smooth.score(off).log_q.mean(), sharp.score(off).log_q.mean() + 1.0);
}

TEST(FlowModel, BadInputIsRejected) {
  const FlowConfig config = small_config("gaussian", false);
  EXPECT_THROW(FlowModel::train(Eigen::MatrixXd(0, 7), Eigen::MatrixXd(0, 7), config, {}), std::invalid_argument);
  EXPECT_THROW(FlowModel::train(Eigen::MatrixXd::Zero(8, 5), Eigen::MatrixXd(0, 7), config, {}), std::invalid_argument);
  EXPECT_THROW(flow::flow_base_from_string("uniform"), std::invalid_argument);
  EXPECT_THROW(FlowModel::create(config, 1).score(Eigen::MatrixXd::Zero(2, 6)), std::invalid_argument);
}

TEST(FlowModel, NonFiniteTrainingDataIsCaught) {
  Eigen::MatrixXd train = correlated_gaussian(32, 7, 11);
  train.setConstant(std::nan(""));
  flow::FlowTrainingOptions options;
  options.epochs = 2;
  EXPECT_THROW(FlowModel::train(train, correlated_gaussian(8, 7, 12), small_config("gaussian", false), options), std::runtime_error);
}

// Learning rates far too high: the weights overflow and from some epoch on no step is finite.
// Training then stops and keeps the best epoch before it (or, when no epoch was good, says so);
// across the rates, on both trainers, the kept-best path is taken at least once.
TEST(FlowModel, DivergenceKeepsTheBestEpochBeforeIt) {
  for (const bool fused : {true, false}) {
    SCOPED_TRACE(fused ? "fused" : "libtorch");
    int kept_best = 0;
    for (const double learning_rate : {1.0, 2.0, 5.0, 10.0}) {
      flow::FlowTrainingOptions options;
      options.epochs = 40;
      options.patience = 40;
      options.learning_rate = learning_rate;
      options.fused_training = fused;
      int skipped = 0;
      options.on_epoch = [&](const flow::FlowEpochReport& r) { skipped += r.skipped_steps; };
      const Eigen::MatrixXd train = correlated_gaussian(256, 7, 11) * 100.0, val = correlated_gaussian(32, 7, 12);
      try {
        const FlowModel model = FlowModel::train(train, val, small_config("gaussian", false), options);
        if (!model.training()["diverged_in_epoch"].is_number()) continue;
        ++kept_best;
        EXPECT_GT(skipped, 0);
        EXPECT_LT(model.training()["best_epoch"].get<int>(), model.training()["diverged_in_epoch"].get<int>());
        EXPECT_TRUE(model.score(val).log_q.allFinite());
      } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("diverged"), std::string::npos) << e.what();
      }
    }
    EXPECT_GT(kept_best, 0);
  }
}

// Seeded work (creating, training, sampling a flow) leaves the process's random sequence where it
// was, and gives the same numbers for the same seed.
TEST(FlowModel, SeededWorkLeavesTheCallersRandomSequenceAlone) {
  torch::manual_seed(5);
  const torch::Tensor expected = torch::randn({4});
  torch::manual_seed(5);
  const FlowModel model = FlowModel::create(small_config("gaussian", false), 9);
  const Eigen::MatrixXd first = model.sample(3, 2);
  EXPECT_TRUE(torch::equal(torch::randn({4}), expected));
  EXPECT_EQ(model.sample(3, 2), first);
}

}  // namespace
}  // namespace feasiflow
