#include "analysis/model/feasibility_score.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "common/readable_number.h"

namespace feasiflow::analysis {

std::string to_string(ScoreKind kind) {
  switch (kind) {
    case ScoreKind::log_q: return "log_q";
    case ScoreKind::near_miss_ratio: return "near_miss_ratio";
    case ScoreKind::ensemble: return "ensemble";
  }
  return "log_q";
}

std::string status(const FeasibilityScore& score) {
  if (!score.out_of_domain.empty()) return "out_of_domain";
  return score.feasible ? "feasible" : "infeasible";
}

std::string verdict_text(const FeasibilityScore& score) {
  if (!score.out_of_domain.empty()) return fmt::format("OUTSIDE THE MODEL'S DOMAIN ({})", fmt::join(score.out_of_domain, "; "));
  return score.feasible ? "feasible" : "INFEASIBLE";
}

std::string score_text(const FeasibilityScore& s, ScoreKind kind, const std::string& score_name, double delta) {
  const char* side = s.feasible ? "≥" : "<";
  using common::readable_number;
  if (kind == ScoreKind::log_q) {
    return fmt::format("log q {} (base {}, log-det {}) {} δ {}", readable_number(s.log_q), readable_number(s.base), readable_number(s.log_det), side,
                       readable_number(delta));
  }
  return fmt::format("{} {} {} δ {} (log q {})", score_name, readable_number(s.score), side, readable_number(delta), readable_number(s.log_q));
}

}  // namespace feasiflow::analysis
