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
};

struct Evaluation {
  std::vector<EvaluationRow> rows;
  std::vector<ClassifierScores> classifiers;
};

// Per classifier: {"name", "column", "auroc": {"5": …, "6": …, "all": …} (null where a part count
// lacks one class), "at_threshold": {"threshold", "tpr", "fpr", "accuracy"} per part count}.
nlohmann::json evaluation_metrics(const Evaluation& evaluation);

// The markdown table: one row per classifier, one AUROC column per part count.
std::string table1_markdown(const Evaluation& evaluation, const nlohmann::json& metrics);

// Writes table1.md, results.json (metrics, details, counts, extra) and scores.csv
// (id, n_parts, label, one column per classifier) into folder, each atomically.
void write_evaluation(const Evaluation& evaluation, const nlohmann::json& extra, const std::filesystem::path& folder);

}  // namespace feasiflow::analysis
