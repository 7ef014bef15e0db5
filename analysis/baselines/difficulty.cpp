#include "analysis/baselines/difficulty.h"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "analysis/baselines/boosted_trees.h"
#include "analysis/baselines/logistic_regression.h"
#include "analysis/metrics/roc.h"
#include "common/atomic_file.h"
#include "common/output_schema.h"
#include "geometry/assembly.h"
#include "geometry/assembly_geometry.h"
#include "samples/dataset/dataset_reading.h"
#include "samples/dataset/design_statistics.h"

namespace feasiflow::analysis {

namespace {

std::vector<double> values(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

bool both_classes(const std::vector<bool>& labels) {
  return std::find(labels.begin(), labels.end(), true) != labels.end() && std::find(labels.begin(), labels.end(), false) != labels.end();
}

// The rows of s with part count n_parts (0: all).
LabelledStatistics group(const LabelledStatistics& s, int n_parts) {
  LabelledStatistics out;
  std::vector<Eigen::Index> rows;
  for (std::size_t i = 0; i < s.ids.size(); ++i) {
    if (n_parts != 0 && s.n_parts[i] != n_parts) continue;
    rows.push_back(static_cast<Eigen::Index>(i));
    out.ids.push_back(s.ids[i]);
    out.feasible.push_back(s.feasible[i]);
    out.n_parts.push_back(s.n_parts[i]);
  }
  out.x.resize(static_cast<Eigen::Index>(rows.size()), s.x.cols());
  for (std::size_t r = 0; r < rows.size(); ++r) out.x.row(static_cast<Eigen::Index>(r)) = s.x.row(rows[r]);
  return out;
}

}  // namespace

LabelledStatistics split_statistics(const std::filesystem::path& data, const std::string& split, const graph::RobotConfig& robot,
                                    const std::function<void(std::size_t, std::size_t)>& progress) {
  std::vector<samples::ManifestRow> rows;
  for (const auto& r : samples::read_manifest(data)) {
    if (r.split == split && (r.feasible == "true" || r.feasible == "false")) rows.push_back(r);
  }
  LabelledStatistics out;
  std::vector<geometry::Assembly> designs;
  for (const auto& r : rows) {
    designs.push_back(geometry::read_assembly(data / r.id));
    out.ids.push_back(r.id);
    out.feasible.push_back(r.feasible == "true");
    out.n_parts.push_back(r.n_parts);
  }
  std::vector<const geometry::Assembly*> pointers;
  for (const auto& d : designs) pointers.push_back(&d);
  const common::PartCatalog catalog = samples::dataset_catalog(data);
  out.names = samples::design_statistic_names(catalog);
  out.x = samples::design_statistics(pointers, robot, catalog, progress);
  return out;
}

ChosenStatistic choose_statistic(const Eigen::MatrixXd& val, const std::vector<bool>& val_feasible) {
  ChosenStatistic best;
  best.val_auroc = -1.0;
  for (Eigen::Index c = 0; c < val.cols(); ++c) {
    const double a = auroc(values(val.col(c)), val_feasible);
    const double separation = std::max(a, 1.0 - a);
    if (separation > best.val_auroc) best = {static_cast<int>(c), a >= 0.5 ? 1.0 : -1.0, separation};
  }
  return best;
}

bool DifficultyReport::within_bounds() const {
  for (const auto& g : groups) {
    if (g.part_count == "all") continue;
    if (g.best.auroc > statistic_bound || g.logistic_auroc > supervised_bound || g.boosted_auroc > supervised_bound) return false;
  }
  return true;
}

DifficultyReport difficulty_report(const LabelledStatistics& val, const LabelledStatistics& test) {
  DifficultyReport report;
  std::set<int> part_counts(test.n_parts.begin(), test.n_parts.end());
  std::vector<int> keys(part_counts.begin(), part_counts.end());
  keys.push_back(0);
  const std::vector<std::string>& names = test.names;
  for (int n_parts : keys) {
    const LabelledStatistics v = group(val, n_parts), t = group(test, n_parts);
    if (!both_classes(t.feasible)) continue;
    DifficultyGroup g;
    g.part_count = n_parts == 0 ? "all" : std::to_string(n_parts);
    g.val_designs = static_cast<int>(v.ids.size());
    g.test_designs = static_cast<int>(t.ids.size());
    for (Eigen::Index c = 0; c < t.x.cols(); ++c) {
      const double a = auroc(values(t.x.col(c)), t.feasible);
      g.statistics.push_back({names[static_cast<std::size_t>(c)], std::max(a, 1.0 - a), a >= 0.5});
      if (g.statistics.back().auroc > g.best.auroc) g.best = g.statistics.back();
    }
    if (both_classes(v.feasible)) {
      g.logistic_auroc = auroc(values(LogisticRegression::fit(v.x, v.feasible).probability(t.x)), t.feasible);
      g.boosted_auroc = auroc(values(BoostedTrees::fit(v.x, v.feasible).log_odds(t.x)), t.feasible);
    }
    report.groups.push_back(std::move(g));
  }
  return report;
}

nlohmann::json to_json(const DifficultyReport& report) {
  nlohmann::json groups = nlohmann::json::object();
  for (const auto& g : report.groups) {
    nlohmann::json statistics = nlohmann::json::object();
    for (const auto& s : g.statistics) statistics[s.name] = {{"auroc", s.auroc}, {"higher_means_feasible", s.higher_means_feasible}};
    groups[g.part_count] = {{"val_designs", g.val_designs},
                            {"test_designs", g.test_designs},
                            {"statistics", statistics},
                            {"best_statistic", {{"name", g.best.name}, {"auroc", g.best.auroc}}},
                            {"logistic_regression_auroc", g.logistic_auroc},
                            {"boosted_trees_auroc", g.boosted_auroc}};
  }
  return {{"what", "test AUROC of simple design statistics (max(A, 1 − A)) and of supervised models on all of them, trained on val"},
          {"bounds", {{"statistic", report.statistic_bound}, {"supervised", report.supervised_bound}}},
          {"within_bounds", report.within_bounds()},
          {"by_part_count", groups}};
}

std::optional<DifficultyReport> write_difficulty_report(
    const std::filesystem::path& data, const std::function<void(const std::string&, std::size_t, std::size_t)>& progress) {
  const graph::RobotConfig robot = samples::dataset_robot(data);
  auto statistics = [&](const std::string& split) {
    return split_statistics(data, split, robot, [&](std::size_t done, std::size_t total) {
      if (progress) progress(split, done, total);
    });
  };
  const LabelledStatistics val = statistics("val"), test = statistics("test");
  if (!both_classes(val.feasible) || !both_classes(test.feasible)) return std::nullopt;
  DifficultyReport report = difficulty_report(val, test);
  common::write_file_atomically(data / "difficulty.json", common::with_schema("difficulty", to_json(report)).dump(2) + "\n");
  return report;
}

std::string difficulty_markdown(const DifficultyReport& report) {
  std::string out = "| test AUROC |";
  for (const auto& g : report.groups) out += g.part_count == "all" ? " all |" : fmt::format(" {} parts |", g.part_count);
  out += "\n| --- |";
  for (std::size_t i = 0; i < report.groups.size(); ++i) out += " --- |";
  out += "\n";
  if (report.groups.empty()) return out;
  for (std::size_t s = 0; s < report.groups.front().statistics.size(); ++s) {
    out += "| " + report.groups.front().statistics[s].name + " |";
    for (const auto& g : report.groups) out += fmt::format(" {:.3f} |", g.statistics[s].auroc);
    out += "\n";
  }
  out += "| **logistic regression, all statistics (labels)** |";
  for (const auto& g : report.groups) out += fmt::format(" {:.3f} |", g.logistic_auroc);
  out += "\n| **boosted trees, all statistics (labels)** |";
  for (const auto& g : report.groups) out += fmt::format(" {:.3f} |", g.boosted_auroc);
  return out + "\n";
}

}  // namespace feasiflow::analysis
