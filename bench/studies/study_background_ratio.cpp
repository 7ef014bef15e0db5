// Study: a likelihood ratio against a background of perturbed feasible designs. Each feasible
// training design gets K near-misses (samples::perturbed_designs: one part moved 5, 10 or 20 mm
// along x or y, kept when the design still holds together and no parts overlap; no planner label),
// and a density of their embeddings is the background. A
// design's score is log q(x) − log q_background(x): typical of feasible designs and untypical of
// near-misses of them. Compared with log q alone, on the test split, per part count, for a
// Gaussian density pair (Mahalanobis with shrinkage), for the model's flow against a flow trained
// on the background, and for an RBF SVM trained to tell the feasible designs from their near-misses.
// Usage: study_background_ratio DATA MODEL [K] [BLOCKS] [EPOCHS]   (EPOCHS 0: the Gaussian rows only)
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis/model/gaussian_likelihood_ratio.h"
#include "analysis/model/mahalanobis_distance.h"
#include "analysis/baselines/supervised_svm.h"
#include "analysis/experiment/table1_experiment.h"
#include "analysis/metrics/roc.h"
#include "bench/studies/score_table_row.h"
#include "samples/dataset/perturbed_designs.h"

namespace {

using namespace feasiflow;

std::vector<graph::GraceGraph> near_misses(const std::vector<samples::LoadedAssembly>& designs, int k, double tolerance_mm, std::uint64_t seed) {
  std::vector<const geometry::Assembly*> assemblies;
  for (const auto& d : designs) assemblies.push_back(&d.assembly);
  samples::PerturbationOptions options;
  options.variants = k;
  options.touch_tolerance_mm = tolerance_mm;
  options.seed = seed;
  std::vector<graph::GraceGraph> out = samples::perturbed_designs(assemblies, options);
  std::fprintf(stderr, "%zu near-misses of %zu designs\n", out.size(), designs.size());
  return out;
}

using studies::as_vector;

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: study_background_ratio DATA MODEL [K] [BLOCKS] [EPOCHS]\n");
    return 2;
  }
  const int k = argc > 3 ? std::atoi(argv[3]) : 4, blocks = argc > 4 ? std::atoi(argv[4]) : 109, epochs = argc > 5 ? std::atoi(argv[5]) : 60;
  const analysis::DatasetSplits splits = analysis::load_splits(argv[1]);
  const analysis::FeasibilityModel model = analysis::FeasibilityModel::load(argv[2]);
  const std::vector<bool> val_labels = samples::feasible_labels(splits.val), test_labels = samples::feasible_labels(splits.test);
  const Eigen::MatrixXd train = model.embed(samples::graphs_of(splits.train)), val = model.embed(samples::graphs_of(splits.val)),
                        test = model.embed(samples::graphs_of(splits.test));
  std::vector<samples::LoadedAssembly> val_feasible;
  for (const auto& a : splits.val) {
    if (a.row.feasible == "true") val_feasible.push_back(a);
  }
  const Eigen::MatrixXd background = model.embed(near_misses(splits.train, k, splits.robot.touch_tolerance_mm, 1));
  const Eigen::MatrixXd background_val = model.embed(near_misses(val_feasible, 1, splits.robot.touch_tolerance_mm, 2));

  std::printf("| score | val AUROC | test 5 parts | test 6 parts | test all |\n| --- | --- | --- | --- | --- |\n");
  const Eigen::VectorXd flow_val = model.flow.score(val).log_q, flow_test = model.flow.score(test).log_q;
  studies::print_score_row("log q (the model's flow)", flow_test, flow_val, splits.test, test_labels, val_labels);
  for (double shrinkage : {1e-3, 1e-2, 1e-1}) {
    const auto f = analysis::MahalanobisDistance::fit(train, shrinkage), b = analysis::MahalanobisDistance::fit(background, shrinkage);
    const auto ratio = analysis::GaussianLikelihoodRatio::fit(train, background, shrinkage);
    studies::print_score_row(fmt::format("Gaussian feasible, λ {:g}", shrinkage), f.score(test), f.score(val), splits.test, test_labels, val_labels);
    studies::print_score_row(fmt::format("Gaussian ratio, λ {:g}", shrinkage), ratio.score(test), ratio.score(val), splits.test, test_labels, val_labels);
    // The flow's log q against the Gaussian background (MahalanobisDistance's score is twice its log-density up to a constant).
    studies::print_score_row(fmt::format("flow − Gaussian background, λ {:g}", shrinkage), flow_test - 0.5 * b.score(test), flow_val - 0.5 * b.score(val),
                             splits.test, test_labels, val_labels);
  }
  // A classifier of the feasible train designs against their near-misses (synthetic negatives, no
  // planner label): the labelled ceiling's RBF SVM, trained on them instead of val's labels.
  {
    Eigen::MatrixXd x(train.rows() + background.rows(), train.cols());
    x << train, background;
    std::vector<bool> positive(static_cast<std::size_t>(train.rows()), true);
    positive.resize(static_cast<std::size_t>(x.rows()), false);
    const analysis::SupervisedSvm svm = analysis::SupervisedSvm::fit(x, positive);
    studies::print_score_row("RBF SVM, feasible vs near-miss designs (no planner label)", svm.score(test), svm.score(val), splits.test, test_labels, val_labels);
  }
  // The ratio and the flow's log q together: each standardised by its spread on val, the flow's
  // weighted by α.
  {
    const auto ratio = analysis::GaussianLikelihoodRatio::fit(train, background, 1e-3);
    const Eigen::VectorXd r_val = ratio.score(val), r_test = ratio.score(test);
    const auto spread = [](const Eigen::VectorXd& v) { return std::sqrt((v.array() - v.mean()).square().mean()); };
    const double r_scale = spread(r_val), q_scale = spread(flow_val);
    for (double alpha : {0.25, 0.5, 1.0}) {
      studies::print_score_row(fmt::format("ratio (λ 0.001) + {:g} · log q, each over its val spread", alpha), r_test / r_scale + alpha * flow_test / q_scale,
                               r_val / r_scale + alpha * flow_val / q_scale, splits.test, test_labels, val_labels);
    }
  }
  // One ratio per part count: the feasible and near-miss Gaussians of the designs of n parts score
  // the designs of n parts.
  const auto of_parts = [](const std::vector<samples::LoadedAssembly>& designs, int n) {
    std::vector<samples::LoadedAssembly> out;
    for (const auto& d : designs) {
      if (d.row.n_parts == n) out.push_back(d);
    }
    return out;
  };
  std::vector<int> counts;
  for (const auto& d : splits.train) {
    if (std::find(counts.begin(), counts.end(), d.row.n_parts) == counts.end()) counts.push_back(d.row.n_parts);
  }
  for (double shrinkage : {1e-3, 1e-2, 1e-1}) {
    Eigen::VectorXd val_score(val.rows()), test_score(test.rows());
    for (int n : counts) {
      const auto train_n = of_parts(splits.train, n);
      const auto ratio = analysis::GaussianLikelihoodRatio::fit(model.embed(samples::graphs_of(train_n)),
                                                                model.embed(near_misses(train_n, k, splits.robot.touch_tolerance_mm, 1)), shrinkage);
      const Eigen::VectorXd v = ratio.score(val), t = ratio.score(test);
      for (Eigen::Index i = 0; i < val.rows(); ++i) {
        if (splits.val[static_cast<std::size_t>(i)].row.n_parts == n) val_score(i) = v(i);
      }
      for (Eigen::Index i = 0; i < test.rows(); ++i) {
        if (splits.test[static_cast<std::size_t>(i)].row.n_parts == n) test_score(i) = t(i);
      }
    }
    studies::print_score_row(fmt::format("Gaussian ratio per part count, λ {:g}", shrinkage), test_score, val_score, splits.test, test_labels, val_labels);
  }
  if (epochs == 0) return 0;  // the Gaussian rows only
  flow::FlowConfig config = model.flow.config();
  config.blocks = blocks;
  flow::FlowTrainingOptions options = analysis::feasibility_flow_training();
  options.epochs = epochs;
  options.patience = 10;
  options.learning_rate = 1e-4;
  options.validation_score = [&](const Eigen::VectorXd& background_log_q) {
    return analysis::auroc(as_vector(flow_val - background_log_q), val_labels);
  };
  options.on_epoch = [](const flow::FlowEpochReport& r) {
    std::fprintf(stderr, "  background epoch %d: NLL %.3f, val ratio AUROC %.4f, %.1f s\n", r.epoch, r.train_nll, r.val_score, r.seconds);
  };
  const flow::FlowModel bg = flow::FlowModel::train(background, val, config, options);
  const Eigen::VectorXd bg_val = bg.score(val).log_q, bg_test = bg.score(test).log_q;
  studies::print_score_row(fmt::format("−log q_background (flow, {} blocks)", blocks), -bg_test, -bg_val, splits.test, test_labels, val_labels);
  studies::print_score_row(fmt::format("log q − log q_background (flows, {} blocks)", blocks), flow_test - bg_test, flow_val - bg_val, splits.test, test_labels,
                           val_labels);
  // The same background flow selected by its own likelihood on held-out background designs (no
  // validation label at all).
  options.validation_score = nullptr;
  const flow::FlowModel bg_nll = flow::FlowModel::train(background, background_val, config, options);
  const Eigen::VectorXd b2_val = bg_nll.score(val).log_q, b2_test = bg_nll.score(test).log_q;
  studies::print_score_row("log q − log q_background (background flow by its own val NLL)", flow_test - b2_test, flow_val - b2_val, splits.test, test_labels,
                           val_labels);
  return 0;
}
