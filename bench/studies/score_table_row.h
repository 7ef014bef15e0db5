// One row of a study's score table: the val AUROC and the test AUROC on 5 parts, 6 parts and all,
// printed as a Markdown row "| name | val | 5 | 6 | all |". Scores: one per design of the split, in
// split order; higher means feasible.
#pragma once

#include <fmt/format.h>

#include <Eigen/Core>
#include <cstdio>
#include <string>
#include <vector>

#include "analysis/metrics/roc.h"
#include "samples/dataset/dataset_reading.h"

namespace feasiflow::studies {

inline std::vector<double> as_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

inline void print_score_row(const std::string& name, const Eigen::VectorXd& test_score, const Eigen::VectorXd& val_score,
                            const std::vector<samples::LoadedAssembly>& test, const std::vector<bool>& test_labels,
                            const std::vector<bool>& val_labels) {
  std::string row = fmt::format("| {} | {:.3f} |", name, analysis::auroc(as_vector(val_score), val_labels));
  for (int n : {5, 6, 0}) {
    std::vector<double> s;
    std::vector<bool> positive;
    for (std::size_t i = 0; i < test.size(); ++i) {
      if (n != 0 && test[i].row.n_parts != n) continue;
      s.push_back(test_score(static_cast<Eigen::Index>(i)));
      positive.push_back(test_labels[i]);
    }
    row += fmt::format(" {:.3f} |", analysis::auroc(s, positive));
  }
  std::printf("%s\n", row.c_str());
  std::fflush(stdout);
}

}  // namespace feasiflow::studies
