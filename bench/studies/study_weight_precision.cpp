// Study: what 16-bit weights (flow::WeightPrecision) change in a trained model's scores. For the
// val and test designs of a data set: log q with float32, bf16 and fp16 coupling weights against
// the fused float32 path — |Δ log q| (median, 90th percentile, largest; the largest relative to
// |log q|; the largest among the designs near or above δ, log q ≥ δ − 10), the designs whose
// verdict at the model's δ flips, and the test AUROC (5 parts, 6 parts, all) of each. The first
// row is float32 rounding alone: LibTorch's modules against the fused path, both float32.
// Usage: study_weight_precision DATA MODEL
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis/experiment/table1_experiment.h"
#include "analysis/metrics/roc.h"

namespace {

using namespace feasiflow;

double test_auroc(const Eigen::VectorXd& score, const analysis::DatasetSplits& splits, const std::vector<bool>& labels, int parts) {
  std::vector<double> s;
  std::vector<bool> positive;
  for (std::size_t i = 0; i < splits.test.size(); ++i) {
    if (parts != 0 && splits.test[i].row.n_parts != parts) continue;
    s.push_back(score(static_cast<Eigen::Index>(i)));
    positive.push_back(labels[i]);
  }
  return analysis::auroc(s, positive);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: study_weight_precision DATA MODEL\n");
    return 2;
  }
  const analysis::DatasetSplits splits = analysis::load_splits(argv[1]);
  analysis::FeasibilityModel model = analysis::FeasibilityModel::load(argv[2]);
  if (model.near_miss_ratio) {
    std::fprintf(stderr, "%s: scored by its near-miss ratio, whose δ is not on log q: give a model scored by log q\n", argv[2]);
    return 2;
  }
  const std::vector<bool> test_labels = samples::feasible_labels(splits.test);
  Eigen::MatrixXd x(static_cast<Eigen::Index>(splits.val.size() + splits.test.size()), model.flow.config().dim);
  x << model.embed(samples::graphs_of(splits.val)), model.embed(samples::graphs_of(splits.test));
  const Eigen::Index n_test = static_cast<Eigen::Index>(splits.test.size());
  std::printf("%d blocks, %s base; %zu val + %zu test designs; δ %.4f\n\n", model.flow.config().blocks,
              flow::to_string(model.flow.config().base).c_str(), splits.val.size(), splits.test.size(), model.delta);
  std::printf("| weights | abs Δ log q: median / 90 %% / max | max rel Δ | max abs Δ, log q ≥ δ − 10 | verdicts flipped at δ | test AUROC 5 / 6 / all |\n");
  std::printf("| --- | --- | --- | --- | --- | --- |\n");
  const Eigen::VectorXd exact = model.flow.score(x).log_q;
  const auto row = [&](const char* name, const Eigen::VectorXd& log_q) {
    const Eigen::ArrayXd delta = (log_q - exact).array().abs();
    std::vector<double> sorted(delta.data(), delta.data() + delta.size());
    std::sort(sorted.begin(), sorted.end());
    double near_delta = 0.0;
    int flipped = 0;
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      flipped += (log_q(i) >= model.delta) != (exact(i) >= model.delta);
      if (exact(i) >= model.delta - 10) near_delta = std::max(near_delta, delta(i));
    }
    const Eigen::VectorXd test = log_q.tail(n_test);
    std::printf("| %s | %.3g / %.3g / %.3g | %.3g | %.3g | %d of %lld | %.4f / %.4f / %.4f |\n", name, sorted[sorted.size() / 2],
                sorted[sorted.size() * 9 / 10], sorted.back(), (delta / exact.array().abs().max(1.0)).maxCoeff(), near_delta, flipped,
                static_cast<long long>(x.rows()), test_auroc(test, splits, test_labels, 5), test_auroc(test, splits, test_labels, 6),
                test_auroc(test, splits, test_labels, 0));
    std::fflush(stdout);
  };
  row("float32, LibTorch's modules", model.flow.score_with_torch(x).log_q);
  for (const auto& [name, precision] : {std::pair{"float32", flow::WeightPrecision::float32}, std::pair{"bf16", flow::WeightPrecision::bfloat16},
                                        std::pair{"fp16", flow::WeightPrecision::float16}}) {
    model.flow.set_inference_precision(precision);
    row(name, model.flow.score(x).log_q);
  }
  return 0;
}
