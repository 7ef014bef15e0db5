// The batch report: for a set of designs scored by a feasibility model and explained by
// analysis::explain_design, index.html (summary, then one section per design), summary.json and
// the PNGs it links, all in one folder, self-contained (relative links, no external resources,
// readable without a server). The report presents; the explanations (gradient maps, searches for
// counterfactuals) are computed before it.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "analysis/explanations/explain_design.h"
#include "analysis/metrics/evaluation.h"
#include "analysis/model/feasibility_model.h"
#include "geometry/assembly.h"
#include "geometry/assembly_geometry.h"

namespace feasiflow::reports {

struct ReportDesign {
  std::string id;
  geometry::Assembly assembly;              // its label, when present, gives the class
  analysis::DesignExplanation explanation;  // of assembly, by analysis::explain_design
};

struct ReportOptions {
  int tsne_iterations = 1000;
  geometry::GeometryOptions geometry;  // for the designs' graphs and renders, as the explanations had them
};

struct ReportSummary {
  std::size_t designs = 0, predicted_feasible = 0, predicted_infeasible = 0;
  std::size_t outside_domain = 0;  // no verdict: outside the model's domain (not counted above)
  double seconds = 0.0, seconds_per_design = 0.0;
};

// Checks that out can take a report: absent, empty or an earlier report (which the new one
// replaces); throws common::InputError naming --out otherwise (a file, a folder of other files).
// Returns its absolute path.
std::filesystem::path check_report_folder(const std::filesystem::path& out);

// evaluation: the classifiers' scores on the same designs (e.g. from analysis::evaluate_classifiers),
// drawn as ROC curves and Table 1; without it, designs labelled with both classes give the flow's
// own ROC and row. progress(done, total) after each design. The report is written beside out and
// moved into place at the end, replacing an earlier report there.
ReportSummary write_report(const analysis::FeasibilityModel& model, const std::vector<ReportDesign>& designs,
                           std::optional<analysis::Evaluation> evaluation, const ReportOptions& options,
                           const std::filesystem::path& out, const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace feasiflow::reports
