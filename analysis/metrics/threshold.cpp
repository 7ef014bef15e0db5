#include "analysis/metrics/threshold.h"

#include <cmath>

#include "analysis/metrics/roc.h"

namespace feasiflow::analysis {

namespace {

// The curve's first point is (0, 0) at threshold +∞; a threshold above every score is reported
// as the largest finite one nudged up, so that it stays a usable number.
ThresholdChoice choice(const RocPoint& p, const std::vector<double>& scores) {
  double threshold = p.threshold;
  if (std::isinf(threshold)) {
    double top = -INFINITY;
    for (double s : scores) top = std::max(top, s);
    threshold = std::nextafter(top, INFINITY);
  }
  return {threshold, p.true_positive_rate, p.false_positive_rate};
}

}  // namespace

ThresholdChoice youden_threshold(const std::vector<double>& scores, const std::vector<bool>& positive) {
  const std::vector<RocPoint> curve = roc_curve(scores, positive);
  const RocPoint* best = &curve.front();
  for (const RocPoint& p : curve) {
    if (p.true_positive_rate - p.false_positive_rate > best->true_positive_rate - best->false_positive_rate) best = &p;
  }
  return choice(*best, scores);
}

ThresholdChoice threshold_at_false_positive_rate(const std::vector<double>& scores, const std::vector<bool>& positive,
                                                 double max_false_positive_rate) {
  const std::vector<RocPoint> curve = roc_curve(scores, positive);
  const RocPoint* best = &curve.front();
  for (const RocPoint& p : curve) {
    if (p.false_positive_rate <= max_false_positive_rate && p.true_positive_rate > best->true_positive_rate) best = &p;
  }
  return choice(*best, scores);
}

}  // namespace feasiflow::analysis
