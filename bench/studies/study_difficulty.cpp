// Study: which design statistics let a supervised model predict a data set's labels. For each part
// count, the test AUROC of logistic regression and boosted trees trained on val with all the
// statistics, without the planner's blocking counts, and without each statistic in turn; and, for
// matched pairs, how often the feasible half of a pair has the larger value of each statistic
// (0.5: the statistic says nothing within a pair).
// Usage: study_difficulty DATA
#include <cstdio>
#include <map>
#include <set>
#include <string>

#include "analysis/baselines/boosted_trees.h"
#include "analysis/baselines/difficulty.h"
#include "analysis/baselines/logistic_regression.h"
#include "analysis/metrics/roc.h"
#include "samples/dataset/design_statistics.h"

namespace {

using namespace feasiflow;

Eigen::MatrixXd columns(const Eigen::MatrixXd& x, const std::vector<int>& keep) {
  Eigen::MatrixXd out(x.rows(), static_cast<Eigen::Index>(keep.size()));
  for (std::size_t c = 0; c < keep.size(); ++c) out.col(static_cast<Eigen::Index>(c)) = x.col(keep[c]);
  return out;
}

analysis::LabelledStatistics rows_of(const analysis::LabelledStatistics& s, int n_parts) {
  analysis::LabelledStatistics out;
  std::vector<Eigen::Index> rows;
  for (std::size_t i = 0; i < s.ids.size(); ++i) {
    if (s.n_parts[i] != n_parts) continue;
    rows.push_back(static_cast<Eigen::Index>(i));
    out.ids.push_back(s.ids[i]);
    out.feasible.push_back(s.feasible[i]);
    out.n_parts.push_back(n_parts);
  }
  out.x.resize(static_cast<Eigen::Index>(rows.size()), s.x.cols());
  for (std::size_t r = 0; r < rows.size(); ++r) out.x.row(static_cast<Eigen::Index>(r)) = s.x.row(rows[r]);
  return out;
}

std::pair<double, double> supervised(const analysis::LabelledStatistics& val, const analysis::LabelledStatistics& test,
                                     const std::vector<int>& keep) {
  auto v = [](const Eigen::VectorXd& e) { return std::vector<double>(e.data(), e.data() + e.size()); };
  const Eigen::MatrixXd xv = columns(val.x, keep), xt = columns(test.x, keep);
  return {analysis::auroc(v(analysis::LogisticRegression::fit(xv, val.feasible).probability(xt)), test.feasible),
          analysis::auroc(v(analysis::BoostedTrees::fit(xv, val.feasible).log_odds(xt)), test.feasible)};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: study_difficulty DATA\n");
    return 2;
  }
  const analysis::LabelledStatistics val = analysis::split_statistics(argv[1], "val", {}), test = analysis::split_statistics(argv[1], "test", {});
  const std::vector<std::string>& names = val.names;
  const int n = static_cast<int>(names.size());
  std::vector<int> all(static_cast<std::size_t>(n));
  for (int c = 0; c < n; ++c) all[static_cast<std::size_t>(c)] = c;
  std::vector<int> without_blocking;
  for (int c = 0; c < n; ++c) {
    if (names[static_cast<std::size_t>(c)].rfind("blocked", 0) != 0 && names[static_cast<std::size_t>(c)] != "parts_that_cannot_go_last") {
      without_blocking.push_back(c);
    }
  }
  for (int parts : std::set<int>(test.n_parts.begin(), test.n_parts.end())) {
    const auto v = rows_of(val, parts), t = rows_of(test, parts);
    std::printf("%d parts (%zu val, %zu test)\n", parts, v.ids.size(), t.ids.size());
    auto [l, b] = supervised(v, t, all);
    std::printf("  all statistics:                 logistic %.3f  boosted %.3f\n", l, b);
    std::tie(l, b) = supervised(v, t, without_blocking);
    std::printf("  without the blocking counts:    logistic %.3f  boosted %.3f\n", l, b);
    for (int drop = 0; drop < n; ++drop) {
      std::vector<int> keep;
      for (int c : all) {
        if (c != drop) keep.push_back(c);
      }
      std::tie(l, b) = supervised(v, t, keep);
      std::printf("  without %-26s logistic %.3f  boosted %.3f\n", names[static_cast<std::size_t>(drop)].c_str(), l, b);
    }
    // Within matched pairs <id>-0 / <id>-1.
    std::map<std::string, std::size_t> row_of;
    for (std::size_t i = 0; i < t.ids.size(); ++i) row_of[t.ids[i]] = i;
    std::vector<double> larger(static_cast<std::size_t>(n), 0.0), ties(static_cast<std::size_t>(n), 0.0);
    int pairs = 0;
    for (const auto& [id, i] : row_of) {
      if (id.size() < 2 || id.substr(id.size() - 2) != "-0") continue;
      const auto partner = row_of.find(id.substr(0, id.size() - 2) + "-1");
      if (partner == row_of.end()) continue;
      ++pairs;
      const std::size_t f = t.feasible[i] ? i : partner->second, g = t.feasible[i] ? partner->second : i;
      for (int c = 0; c < n; ++c) {
        const double a = t.x(static_cast<Eigen::Index>(f), c), z = t.x(static_cast<Eigen::Index>(g), c);
        larger[static_cast<std::size_t>(c)] += a > z ? 1.0 : 0.0;
        ties[static_cast<std::size_t>(c)] += a == z ? 1.0 : 0.0;
      }
    }
    if (pairs == 0) continue;
    std::printf("  within %d test pairs: the feasible half larger / equal\n", pairs);
    for (int c = 0; c < n; ++c) {
      std::printf("    %-28s %.2f / %.2f\n", names[static_cast<std::size_t>(c)].c_str(), larger[static_cast<std::size_t>(c)] / pairs,
                  ties[static_cast<std::size_t>(c)] / pairs);
    }
  }
  return 0;
}
