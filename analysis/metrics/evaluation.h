// Evaluating feasibility classifiers on a labelled test set: AUROC per part count (exact, ties
// counted one half), rates at each classifier's own threshold, and the files anyone can recompute
// them from: table1.md (the paper's Table 1 layout), results.json and scores.csv.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace feasiflow::analysis {

struct EvaluationRow {
  std::string id;
  int n_parts = 0;
  bool feasible = false;
};

struct ClassifierScores {
  std::string name;               // e.g. "GRACE + NF, Gaussian base, 749 layers"
  std::string column;             // scores.csv column, e.g. "nf_gaussian"
  std::vector<double> scores;     // one per row, higher = more feasible
  std::optional<double> threshold;  // predicted feasible when score ≥ threshold, if it has one
  nlohmann::json details;         // how it was configured or chosen
  // Its scores of the validation designs (Evaluation::val_labels), for operating points chosen
  // there; empty for a classifier trained on them (the labelled ones).
  std::vector<double> val_scores;
};

struct Evaluation {
  std::vector<EvaluationRow> rows;
  std::vector<ClassifierScores> classifiers;
  std::vector<bool> val_labels;  // the validation designs' labels, feasible = true
};

// The validation false-positive rates the operating points are chosen at.
inline const std::vector<double>& operating_point_fprs() {
  static const std::vector<double> fprs{0.01, 0.05};
  return fprs;
}

// Per classifier: {"name", "column", "by_part_count": {"5": …, "6": …, "all": …} each with
// "auroc" and "average_precision" (null where a part count lacks one class) and, at the
// classifier's own threshold, "tpr", "fpr", "accuracy"; "at_val_fpr": per rate of
// operating_point_fprs(), the threshold chosen on val (the highest val TPR with val FPR at most
// the rate) and the test TPR and FPR it gives on all test designs (absent without val scores)}.
nlohmann::json evaluation_metrics(const Evaluation& evaluation);

// The markdown tables: one row per classifier, one AUROC column per part count; then the
// operating points: test TPR (FPR) at 1 % and 5 % val FPR, and the average precision.
std::string table1_markdown(const Evaluation& evaluation, const nlohmann::json& metrics);

// Writes table1.md, results.json (metrics, details, counts, extra) and scores.csv
// (id, n_parts, label, one column per classifier) into folder, each atomically.
void write_evaluation(const Evaluation& evaluation, const nlohmann::json& extra, const std::filesystem::path& folder);

}  // namespace feasiflow::analysis
