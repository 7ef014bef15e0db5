// Study: is a feasible design a local maximum of the near-miss ratio among its own one-part moves?
// A design's near-misses (samples::perturbed_designs: every one-part move of 5, 10 or 20 mm that
// keeps it together and overlap-free; no planner label) are embedded and scored by the model's
// ratio r; the design's local contrast is r(x) − max r(moves) or r(x) − mean r(moves). An
// infeasible design whose fault is a misplaced part has a move that undoes it; a feasible one's
// moves make it worse. Compared with r(x) alone: the val AUROC and the test AUROC per part count.
// A design without a valid move gets a contrast of 0 (no neighbour better or worse).
// Usage: study_local_contrast DATA RATIO_MODEL [K]   (K: moves per design, at most; default all)
// Figures: docs/decisions/near-miss-local-contrast.md.
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include <tbb/parallel_for.h>

#include "analysis/experiment/table1_experiment.h"
#include "bench/studies/score_table_row.h"
#include "samples/dataset/perturbed_designs.h"

namespace {

using namespace feasiflow;

// The ratios of each design's moves, design by design.
std::vector<std::vector<double>> move_ratios(const analysis::FeasibilityModel& model, const std::vector<samples::LoadedAssembly>& designs, int k,
                                             double tolerance_mm) {
  samples::PerturbationOptions options;
  options.variants = k;
  options.touch_tolerance_mm = tolerance_mm;
  std::vector<std::vector<graph::GraceGraph>> per_design(designs.size());
  tbb::parallel_for(std::size_t{0}, designs.size(), [&](std::size_t i) { per_design[i] = samples::perturbed_designs({&designs[i].assembly}, options); });
  std::vector<graph::GraceGraph> all;
  for (auto& g : per_design) all.insert(all.end(), g.begin(), g.end());
  std::fprintf(stderr, "  %zu moves of %zu designs\n", all.size(), designs.size());
  const Eigen::VectorXd s = model.near_miss_ratio->score(model.embed(all));
  std::vector<std::vector<double>> out;
  Eigen::Index at = 0;
  for (const auto& g : per_design) {
    out.emplace_back(s.data() + at, s.data() + at + static_cast<Eigen::Index>(g.size()));
    at += static_cast<Eigen::Index>(g.size());
  }
  return out;
}

Eigen::VectorXd contrast(const Eigen::VectorXd& own, const std::vector<std::vector<double>>& moves, int use, bool by_max) {
  Eigen::VectorXd out(own.size());
  for (Eigen::Index i = 0; i < own.size(); ++i) {
    const auto& m = moves[static_cast<std::size_t>(i)];
    const std::size_t n = std::min<std::size_t>(m.size(), static_cast<std::size_t>(use));
    if (n == 0) {
      out(i) = 0;
      continue;
    }
    double agg = by_max ? m[0] : 0;
    for (std::size_t j = 0; j < n; ++j) agg = by_max ? std::max(agg, m[j]) : agg + m[j] / static_cast<double>(n);
    out(i) = own(i) - agg;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: study_local_contrast DATA RATIO_MODEL [K]\n");
    return 2;
  }
  const int k = argc > 3 ? std::atoi(argv[3]) : 1000;
  if (k < 1) {
    std::fprintf(stderr, "K must be a positive number of moves, not %s\n", argv[3]);
    return 2;
  }
  const analysis::DatasetSplits splits = analysis::load_splits(argv[1]);
  const analysis::FeasibilityModel model = analysis::FeasibilityModel::load(argv[2]);
  if (!model.near_miss_ratio) {
    std::fprintf(stderr, "%s: not a near-miss ratio model\n", argv[2]);
    return 2;
  }
  const std::vector<bool> val_labels = samples::feasible_labels(splits.val), test_labels = samples::feasible_labels(splits.test);
  const Eigen::VectorXd r_val = model.near_miss_ratio->score(model.embed(samples::graphs_of(splits.val)));
  const Eigen::VectorXd r_test = model.near_miss_ratio->score(model.embed(samples::graphs_of(splits.test)));
  const auto m_val = move_ratios(model, splits.val, k, splits.robot.touch_tolerance_mm);
  const auto m_test = move_ratios(model, splits.test, k, splits.robot.touch_tolerance_mm);
  std::printf("| score | val AUROC | test 5 parts | test 6 parts | test all |\n| --- | --- | --- | --- | --- |\n");
  studies::print_score_row("r(x), the model's ratio", r_test, r_val, splits.test, test_labels, val_labels);
  for (int use : {4, 12, 1000}) {
    const std::string moves = use == 1000 ? "all moves" : fmt::format("{} moves", use);
    studies::print_score_row("r(x) − max r(moves), " + moves, contrast(r_test, m_test, use, true), contrast(r_val, m_val, use, true), splits.test,
                             test_labels, val_labels);
    studies::print_score_row("r(x) − mean r(moves), " + moves, contrast(r_test, m_test, use, false), contrast(r_val, m_val, use, false), splits.test,
                             test_labels, val_labels);
    studies::print_score_row("r(x) − ½ mean r(moves), " + moves, r_test - 0.5 * (r_test - contrast(r_test, m_test, use, false)),
                             r_val - 0.5 * (r_val - contrast(r_val, m_val, use, false)), splits.test, test_labels, val_labels);
  }
  return 0;
}
