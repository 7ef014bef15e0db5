// The difficulty report of a labelled data set: how well simple statistics of a design (no
// learning, samples/dataset/design_statistics.h) and supervised models on all of them separate
// feasible from infeasible designs on the test split, per part count. A benchmark on which one of
// them does as well as a learned one-class model cannot show what the learned model adds.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graph/planner/robot_config.h"

namespace feasiflow::analysis {

// The design statistics of one split's labelled designs.
struct LabelledStatistics {
  std::vector<std::string> ids;
  std::vector<std::string> names;  // the statistics' names (samples::design_statistic_names of the data set's catalog)
  Eigen::MatrixXd x;           // [n, names.size()]
  std::vector<bool> feasible;  // the planner's labels
  std::vector<int> n_parts;
};

// Reads the designs of `split` labelled feasible or infeasible from the data set folder data
// (manifest.csv) and computes their statistics (contacts only, the robot's planner for the blocking
// counts). progress(done, total) after each design. Throws InputError for a bad manifest or design.
LabelledStatistics split_statistics(const std::filesystem::path& data, const std::string& split, const graph::RobotConfig& robot,
                                    const std::function<void(std::size_t, std::size_t)>& progress = {});

struct StatisticSeparation {
  std::string name;
  double auroc = 0.5;              // max(A, 1 − A): a statistic separating either way counts
  bool higher_means_feasible = true;
};

struct DifficultyGroup {
  std::string part_count;          // "5", "6", …, or "all"
  int val_designs = 0, test_designs = 0;
  std::vector<StatisticSeparation> statistics;  // test AUROC of each, in column order
  StatisticSeparation best;        // the statistic of largest test AUROC
  double logistic_auroc = 0.5;     // logistic regression on all statistics, trained on val
  double boosted_auroc = 0.5;      // boosted trees on all statistics, trained on val
};

struct DifficultyReport {
  std::vector<DifficultyGroup> groups;  // per part count, then "all"
  // The bounds a benchmark should stay under: every single statistic, and the supervised models.
  double statistic_bound = 0.65, supervised_bound = 0.75;
  bool within_bounds() const;           // per part count
};

// The best single statistic for a validation set: the column and direction of largest AUROC.
struct ChosenStatistic {
  int column = 0;
  double sign = 1.0;  // the statistic times sign is higher for feasible designs
  double val_auroc = 0.5;
};
ChosenStatistic choose_statistic(const Eigen::MatrixXd& val, const std::vector<bool>& val_feasible);

// Supervised models are trained on val and scored on test, per group; a group lacking a class in
// either split is skipped.
DifficultyReport difficulty_report(const LabelledStatistics& val, const LabelledStatistics& test);

nlohmann::json to_json(const DifficultyReport& report);

// The report of the data set in folder data, written to data/difficulty.json: statistics of its
// val and test splits with the data set's robot (dataset.json), then difficulty_report. Nothing
// (and no file) when val or test lacks feasible or infeasible designs. progress(split, done, total).
std::optional<DifficultyReport> write_difficulty_report(
    const std::filesystem::path& data, const std::function<void(const std::string&, std::size_t, std::size_t)>& progress = {});
// A markdown table: one row per statistic and model, one column per group.
std::string difficulty_markdown(const DifficultyReport& report);

}  // namespace feasiflow::analysis
