// explain_design: the whole explanation of one design's score, as `explain` writes it and
// `report` presents it — the gradient map, the planner's verdict and reasons (from its label or a
// planner run), the diagnosis that compares them, and optionally a planner-verified
// counterfactual.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/explanations/counterfactual.h"
#include "analysis/explanations/diagnosis.h"
#include "analysis/explanations/gradient_map.h"
#include "analysis/model/feasibility_scorer.h"
#include "geometry/assembly.h"
#include "geometry/assembly_geometry.h"
#include "graph/planner/assembly_planner.h"

namespace feasiflow::analysis {

enum class CounterfactualSearch {
  none,
  if_predicted_infeasible,  // only for a design inside the model's domain the model scores below δ (the report)
  always,
};

struct ExplainOptions {
  // Run the planner for its verdict and reasons; otherwise the design's label gives them, when
  // it has one.
  bool plan = false;
  CounterfactualSearch counterfactual = CounterfactualSearch::none;
  CounterfactualOptions search;  // its robot is the planner's
};

// Where the planner's verdict comes from.
enum class VerdictSource { none, label, planner };

struct DesignExplanation {
  std::string design;                              // the design's name
  GradientMap map;                                 // the score, log q and its terms, δ and the attributions
  VerdictSource verdict_source = VerdictSource::none;
  std::optional<graph::PlanStatus> planner_status;  // nothing when there is no verdict
  std::vector<graph::BlockedPart> reasons;         // for the first deepest partial sequence
  std::optional<Diagnosis> diagnosis;              // when there are reasons
  std::optional<Counterfactual> counterfactual;    // when one was searched
};

DesignExplanation explain_design(const FeasibilityScorer& model, const geometry::Assembly& design, geometry::SegmentedMeshCache& cache,
                                 const ExplainOptions& options);

// The gradient map's JSON (to_json(GradientMap)) with "assembly", "planner" ({"status", "from"}),
// "diagnosis" ({"most_blamed", "named_by_planner", "agree"}) and "counterfactual" (to_json of it)
// where present.
nlohmann::json to_json(const DesignExplanation& explanation);

}  // namespace feasiflow::analysis
