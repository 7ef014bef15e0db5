// The batch report: for a set of designs scored by any feasibility scorer (a model, an ensemble) and explained by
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

#include <Eigen/Core>

#include "analysis/explanations/explain_design.h"
#include "analysis/metrics/evaluation.h"
#include "analysis/model/feasibility_model.h"
#include "analysis/model/feasibility_scorer.h"
#include "flow/flow_model.h"
#include "geometry/assembly.h"
#include "geometry/assembly_geometry.h"

namespace feasiflow::reports {

struct ReportDesign {
  std::string id;                           // its name (assembly.json) or data set id
  std::string path;                         // its folder as given (or in the data set)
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
};

// Scores of all the report's designs at once (encoder passes as one process makes them), the
// embeddings, log q's terms and latents of the scorer's first model (an ensemble's first member),
// their geometry and classes.
struct ScoredDesigns {
  std::vector<geometry::AssemblyGeometry> geometries;
  Eigen::MatrixXd embeddings;
  flow::FlowScores flow_scores;
  std::vector<analysis::FeasibilityScore> scores;
  std::vector<bool> labelled, feasible;
  bool both_classes = false;  // labelled designs of both classes
};
ScoredDesigns score_designs(const analysis::FeasibilityScorer& model, const std::vector<ReportDesign>& designs, const ReportOptions& options);

// Checks that out can take a report: absent, empty or an earlier report (which the new one
// replaces); throws common::InputError naming --out otherwise (a file, a folder of other files).
// Returns its absolute path.
std::filesystem::path check_report_folder(const std::filesystem::path& out);

// A report is written in two steps into a folder (a common::StagedFolder's, moved into place
// after the second), so that blocks of its designs can be written apart — by the ranks of an MPI
// launch, into one shared folder — and joined into the report of one pass, byte for byte.
//
// Step 1, the sections of designs[begin, end): each design's PNGs written under folder/designs/,
// its section of the page and its summary.json entry returned as bytes. Only these designs need
// their explanations. progress() after each design.
std::string write_report_sections(const analysis::FeasibilityScorer& model, const std::vector<ReportDesign>& designs, const ScoredDesigns& scored,
                                  const ReportOptions& options, const std::filesystem::path& folder, std::size_t begin, std::size_t end,
                                  const std::function<void()>& progress = {});

// Step 2, from the bytes of every block in design order (together covering all designs): the
// summary figures, index.html and summary.json into folder. evaluation: the classifiers' scores
// on the same designs (e.g. from analysis::evaluate_classifiers), drawn as ROC curves and Table 1;
// without it, designs labelled with both classes give the flow's own ROC and row.
ReportSummary finish_report(const analysis::FeasibilityScorer& model, const std::vector<ReportDesign>& designs, const ScoredDesigns& scored,
                            std::optional<analysis::Evaluation> evaluation, const ReportOptions& options, const std::filesystem::path& folder,
                            const std::vector<std::string>& sections);

}  // namespace feasiflow::reports
