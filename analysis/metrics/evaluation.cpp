#include "analysis/metrics/evaluation.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>

#include "analysis/metrics/roc.h"
#include "analysis/metrics/threshold.h"
#include "common/atomic_file.h"
#include "common/output_schema.h"
#include "geometry/assembly.h"

namespace feasiflow::analysis {

namespace {

std::set<int> part_counts(const Evaluation& e) {
  std::set<int> counts;
  for (const auto& r : e.rows) counts.insert(r.n_parts);
  return counts;
}

// The rows with n_parts == count (all rows when count is 0).
std::vector<std::size_t> subset(const Evaluation& e, int count) {
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < e.rows.size(); ++i) {
    if (count == 0 || e.rows[i].n_parts == count) rows.push_back(i);
  }
  return rows;
}

nlohmann::json metrics_on(const ClassifierScores& c, const Evaluation& e, const std::vector<std::size_t>& rows) {
  std::vector<double> scores;
  std::vector<bool> positive;
  for (std::size_t i : rows) {
    scores.push_back(c.scores[i]);
    positive.push_back(e.rows[i].feasible);
  }
  const auto n_pos = std::count(positive.begin(), positive.end(), true);
  const auto n_neg = static_cast<std::ptrdiff_t>(positive.size()) - n_pos;
  nlohmann::json out = {{"feasible", n_pos}, {"infeasible", n_neg}};
  out["auroc"] = n_pos > 0 && n_neg > 0 ? nlohmann::json(auroc(scores, positive)) : nlohmann::json();
  out["average_precision"] = n_pos > 0 && n_neg > 0 ? nlohmann::json(average_precision(scores, positive)) : nlohmann::json();
  if (c.threshold) {
    std::size_t tp = 0, fp = 0, right = 0;
    for (std::size_t k = 0; k < scores.size(); ++k) {
      const bool predicted = scores[k] >= *c.threshold;
      tp += predicted && positive[k];
      fp += predicted && !positive[k];
      right += predicted == positive[k];
    }
    out["tpr"] = n_pos > 0 ? nlohmann::json(static_cast<double>(tp) / n_pos) : nlohmann::json();
    out["fpr"] = n_neg > 0 ? nlohmann::json(static_cast<double>(fp) / n_neg) : nlohmann::json();
    out["accuracy"] = scores.empty() ? nlohmann::json() : nlohmann::json(static_cast<double>(right) / scores.size());
  }
  return out;
}

// Test TPR and FPR of score ≥ threshold.
std::pair<double, double> rates(const ClassifierScores& c, const Evaluation& e, double threshold) {
  double tp = 0, fp = 0, pos = 0, neg = 0;
  for (std::size_t i = 0; i < e.rows.size(); ++i) {
    const bool predicted = c.scores[i] >= threshold;
    (e.rows[i].feasible ? pos : neg) += 1;
    (e.rows[i].feasible ? tp : fp) += predicted ? 1 : 0;
  }
  return {pos > 0 ? tp / pos : 0.0, neg > 0 ? fp / neg : 0.0};
}

nlohmann::json operating_points(const ClassifierScores& c, const Evaluation& e) {
  nlohmann::json out = nlohmann::json::object();
  const auto positives = std::count(e.val_labels.begin(), e.val_labels.end(), true);
  if (c.val_scores.size() != e.val_labels.size() || positives == 0 || positives == static_cast<std::ptrdiff_t>(e.val_labels.size())) {
    return out;
  }
  for (double fpr : operating_point_fprs()) {
    const ThresholdChoice t = threshold_at_false_positive_rate(c.val_scores, e.val_labels, fpr);
    const auto [test_tpr, test_fpr] = rates(c, e, t.threshold);
    out[fmt::format("{:g}", fpr)] = {{"threshold", t.threshold}, {"val_tpr", t.true_positive_rate}, {"val_fpr", t.false_positive_rate},
                                     {"test_tpr", test_tpr}, {"test_fpr", test_fpr}};
  }
  return out;
}

// Round-trippable: the AUROC recomputed from the file is the one reported, ties included.
std::string csv_number(double v) { return fmt::format("{:.17g}", v); }

}  // namespace

nlohmann::json evaluation_metrics(const Evaluation& e) {
  nlohmann::json out = nlohmann::json::array();
  for (const ClassifierScores& c : e.classifiers) {
    if (c.scores.size() != e.rows.size()) throw std::invalid_argument(c.name + ": one score per test assembly expected");
    nlohmann::json per_count = nlohmann::json::object();
    for (int count : part_counts(e)) per_count[std::to_string(count)] = metrics_on(c, e, subset(e, count));
    per_count["all"] = metrics_on(c, e, subset(e, 0));
    nlohmann::json entry = {{"name", c.name}, {"column", c.column}, {"threshold", c.threshold ? nlohmann::json(*c.threshold) : nlohmann::json()},
                            {"by_part_count", per_count}, {"details", c.details}};
    const nlohmann::json points = operating_points(c, e);
    if (!points.empty()) entry["at_val_fpr"] = points;
    out.push_back(entry);
  }
  return out;
}

std::string table1_markdown(const Evaluation& e, const nlohmann::json& metrics) {
  const std::set<int> counts = part_counts(e);
  std::string header = "| classifier |", rule = "| --- |";
  for (int count : counts) {
    header += fmt::format(" {} parts |", count);
    rule += " --- |";
  }
  header += " all |\n";
  rule += " --- |\n";
  std::string out = "AUROC on the balanced test set (feasible = positive).\n\n" + header + rule;
  for (const auto& m : metrics) {
    std::string row = "| " + m["name"].get<std::string>() + " |";
    std::vector<std::string> keys;
    for (int count : counts) keys.push_back(std::to_string(count));
    keys.push_back("all");
    for (const auto& key : keys) {
      const auto& a = m["by_part_count"][key]["auroc"];
      row += a.is_null() ? " – |" : fmt::format(" {:.3f} |", a.get<double>());
    }
    out += row + "\n";
  }
  out += "\nTest assemblies:";
  for (int count : counts) {
    const auto& any = metrics.empty() ? nlohmann::json() : metrics[0]["by_part_count"][std::to_string(count)];
    if (!any.is_null()) out += fmt::format(" {} parts: {} feasible + {} infeasible;", count, any["feasible"].get<int>(), any["infeasible"].get<int>());
  }
  out += "\n\nOperating points on all test designs: the threshold chosen on val at a val FPR of at most 1 % or 5 %, "
         "and the test TPR (test FPR) it gives; average precision (feasible = positive).\n\n"
         "| classifier | TPR at 1 % val FPR | TPR at 5 % val FPR | average precision |\n| --- | --- | --- | --- |\n";
  for (const auto& m : metrics) {
    std::string row = "| " + m["name"].get<std::string>() + " |";
    for (double fpr : operating_point_fprs()) {
      const std::string key = fmt::format("{:g}", fpr);
      row += m.contains("at_val_fpr") ? fmt::format(" {:.3f} ({:.3f}) |", m["at_val_fpr"][key]["test_tpr"].get<double>(),
                                                    m["at_val_fpr"][key]["test_fpr"].get<double>())
                                      : " – |";
    }
    const auto& ap = m["by_part_count"]["all"]["average_precision"];
    row += ap.is_null() ? " – |" : fmt::format(" {:.3f} |", ap.get<double>());
    out += row + "\n";
  }
  return out;
}

void write_evaluation(const Evaluation& e, const nlohmann::json& extra, const std::filesystem::path& folder) {
  const nlohmann::json metrics = evaluation_metrics(e);
  std::string csv = "id,n_parts,label";
  for (const auto& c : e.classifiers) csv += "," + c.column;
  csv += "\n";
  for (std::size_t i = 0; i < e.rows.size(); ++i) {
    csv += fmt::format("{},{},{}", e.rows[i].id, e.rows[i].n_parts, e.rows[i].feasible ? "feasible" : "infeasible");
    for (const auto& c : e.classifiers) csv += "," + csv_number(c.scores[i]);
    csv += "\n";
  }
  std::filesystem::create_directories(folder);
  common::write_file_atomically(folder / "scores.csv", csv);
  common::write_file_atomically(folder / "results.json",
                                common::with_schema("evaluation", {{"classifiers", metrics}, {"test_assemblies", e.rows.size()}, {"run", extra}}).dump(2) + "\n");
  common::write_file_atomically(folder / "table1.md", table1_markdown(e, metrics));
}

}  // namespace feasiflow::analysis
