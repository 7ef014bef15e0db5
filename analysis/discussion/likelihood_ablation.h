// The likelihood ablation of the paper's discussion: log q and its two terms (base log-density,
// log|det J|) per assembly, split by label, with summary statistics and histograms on shared bins.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace feasiflow::analysis {

struct TermStatistics {
  std::size_t count = 0;
  double mean = 0.0, std_dev = 0.0, min = 0.0, max = 0.0;
  std::vector<std::size_t> histogram;  // counts on the term's shared bin edges
};

struct TermAblation {
  std::string term;                   // "log_q", "base" or "log_det"
  std::vector<double> bin_edges;      // bins + 1 edges spanning both classes
  TermStatistics feasible, infeasible;
  // Overlap coefficient of the two normalised histograms, Σ min(p_i, q_i): 1 when the classes'
  // distributions coincide, 0 when they are apart.
  double overlap = 0.0;
  double auroc = 0.0;                 // of the term alone as a feasibility score (feasible = positive)
};

// For each term, values[i] belongs to an assembly labelled feasible[i]; both classes must be
// present (std::invalid_argument otherwise) and values finite.
std::vector<TermAblation> likelihood_ablation(const std::vector<double>& log_q, const std::vector<double>& base,
                                              const std::vector<double>& log_det, const std::vector<bool>& feasible, int bins = 30);

nlohmann::json to_json(const std::vector<TermAblation>& ablation);

}  // namespace feasiflow::analysis
