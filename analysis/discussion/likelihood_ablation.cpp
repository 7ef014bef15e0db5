#include "analysis/discussion/likelihood_ablation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/metrics/roc.h"

namespace feasiflow::analysis {

namespace {

TermStatistics statistics(const std::vector<double>& values, const std::vector<bool>& feasible, bool of_class,
                          const std::vector<double>& edges) {
  TermStatistics s;
  s.histogram.assign(edges.size() - 1, 0);
  s.min = INFINITY;
  s.max = -INFINITY;
  double sum = 0.0, sum_sq = 0.0;
  const double width = (edges.back() - edges.front()) / static_cast<double>(s.histogram.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (feasible[i] != of_class) continue;
    const double v = values[i];
    ++s.count;
    sum += v;
    sum_sq += v * v;
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
    const auto bin = width > 0 ? static_cast<std::size_t>((v - edges.front()) / width) : 0;
    ++s.histogram[std::min(bin, s.histogram.size() - 1)];
  }
  s.mean = sum / static_cast<double>(s.count);
  s.std_dev = std::sqrt(std::max(0.0, sum_sq / static_cast<double>(s.count) - s.mean * s.mean));
  return s;
}

TermAblation ablate(const std::string& term, const std::vector<double>& values, const std::vector<bool>& feasible, int bins) {
  if (values.size() != feasible.size()) throw std::invalid_argument(term + ": one value per label expected");
  for (double v : values) {
    if (!std::isfinite(v)) throw std::invalid_argument(term + ": non-finite value");
  }
  TermAblation a;
  a.term = term;
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  const double span = *hi > *lo ? *hi - *lo : 1.0;
  for (int b = 0; b <= bins; ++b) a.bin_edges.push_back(*lo + span * b / bins);
  a.feasible = statistics(values, feasible, true, a.bin_edges);
  a.infeasible = statistics(values, feasible, false, a.bin_edges);
  if (a.feasible.count == 0 || a.infeasible.count == 0) throw std::invalid_argument("the ablation needs both classes");
  for (int b = 0; b < bins; ++b) {
    a.overlap += std::min(static_cast<double>(a.feasible.histogram[b]) / a.feasible.count,
                          static_cast<double>(a.infeasible.histogram[b]) / a.infeasible.count);
  }
  a.auroc = auroc(values, feasible);
  return a;
}

nlohmann::json stats_json(const TermStatistics& s) {
  return {{"count", s.count}, {"mean", s.mean}, {"std", s.std_dev}, {"min", s.min}, {"max", s.max}, {"histogram", s.histogram}};
}

}  // namespace

std::vector<TermAblation> likelihood_ablation(const std::vector<double>& log_q, const std::vector<double>& base,
                                              const std::vector<double>& log_det, const std::vector<bool>& feasible, int bins) {
  if (bins < 1) throw std::invalid_argument("at least one histogram bin");
  return {ablate("log_q", log_q, feasible, bins), ablate("base", base, feasible, bins), ablate("log_det", log_det, feasible, bins)};
}

nlohmann::json to_json(const std::vector<TermAblation>& ablation) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& a : ablation) {
    out.push_back({{"term", a.term}, {"bin_edges", a.bin_edges}, {"feasible", stats_json(a.feasible)},
                   {"infeasible", stats_json(a.infeasible)}, {"overlap", a.overlap}, {"auroc", a.auroc}});
  }
  return out;
}

}  // namespace feasiflow::analysis
