// FeasibilityScore: one design's learned score, its terms and its verdict, as every scorer gives
// it, and how the CLI and the report say it.
#pragma once

#include <string>
#include <vector>

namespace feasiflow::analysis {

// What a scorer's score is (FeasibilityScorer::score_kind): the flow's log q (the paper's), the
// near-miss likelihood ratio, or an ensemble's mean of standardised member scores.
enum class ScoreKind { log_q, near_miss_ratio, ensemble };
// "log_q", "near_miss_ratio", "ensemble": as summary.json and model.json name it.
std::string to_string(ScoreKind kind);

struct FeasibilityScore {
  double score = 0.0;    // the scorer's score, compared with δ: log q, the near-miss ratio or an ensemble's mean (score_name)
  double log_q = 0.0;    // log q(embedding), nats (an ensemble's: its first member's)
  double base = 0.0;     // its base-distribution term
  double log_det = 0.0;  // its log|det J| term
  bool feasible = false; // score ≥ δ
  // Why the design is outside the model's domain (empty: inside, or a model without a domain):
  // then its score says nothing and the design has no verdict.
  std::vector<std::string> out_of_domain;
  std::vector<double> member_scores;  // an ensemble's: each member's own score, in member order (one model: empty)
};

// "feasible", "infeasible" or "out_of_domain": the status the CLI and the report give a design.
std::string status(const FeasibilityScore& score);
// The same for a reader: "feasible", "INFEASIBLE", "OUTSIDE THE MODEL'S DOMAIN (<reasons>)".
std::string verdict_text(const FeasibilityScore& score);
// The score against δ for a reader: for log q "log q -12.34 (base -50.10, log-det 37.76) ≥ δ -20.00",
// for another kind "<score_name> 3.21 ≥ δ 1.05 (log q -12.34)".
std::string score_text(const FeasibilityScore& score, ScoreKind kind, const std::string& score_name, double delta);

}  // namespace feasiflow::analysis
