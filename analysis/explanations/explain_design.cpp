#include "analysis/explanations/explain_design.h"

#include "common/stage_log.h"

namespace feasiflow::analysis {

DesignExplanation explain_design(const FeasibilityScorer& model, const geometry::Assembly& design, geometry::SegmentedMeshCache& cache,
                                 const ExplainOptions& options) {
  DesignExplanation e;
  e.design = design.name;
  {
    common::StageLog stage(design.name + ": gradient map");
    e.map = gradient_map(model, design, cache);
  }
  nlohmann::json reasons;
  if (options.plan) {
    graph::AssemblyPlanner planner(options.search.robot);
    const graph::PlanResult plan = planner.plan(geometry::derive_assembly_geometry(design, cache));
    e.verdict_source = VerdictSource::planner;
    e.planner_status = plan.status;
    reasons = graph::plan_to_json(plan)["reasons"];
  } else if (design.label) {
    e.verdict_source = VerdictSource::label;
    e.planner_status = design.label->feasible ? graph::PlanStatus::feasible : graph::PlanStatus::infeasible;
    reasons = design.label->reasons;
  }
  e.reasons = blocking_reasons(reasons);
  if (!e.reasons.empty()) e.diagnosis = diagnose(e.map, e.reasons);
  const bool search = options.counterfactual == CounterfactualSearch::always ||
                      (options.counterfactual == CounterfactualSearch::if_predicted_infeasible && !e.map.score.feasible &&
                       e.map.score.out_of_domain.empty());
  if (search) {
    common::StageLog stage(design.name + ": counterfactual search");
    e.counterfactual = search_counterfactual(model, design, cache, options.search);
  }
  return e;
}

nlohmann::json to_json(const DesignExplanation& e) {
  nlohmann::json doc = to_json(e.map);
  doc["assembly"] = e.design;
  if (e.planner_status) {
    doc["planner"] = {{"status", graph::to_string(*e.planner_status)},
                      {"from", e.verdict_source == VerdictSource::label ? "label" : "planner"}};
  }
  if (e.diagnosis) {
    doc["diagnosis"] = {{"most_blamed", e.diagnosis->most_blamed},
                        {"named_by_planner", std::vector<std::string>(e.diagnosis->named.begin(), e.diagnosis->named.end())},
                        {"agree", e.diagnosis->agree}};
  }
  if (e.counterfactual) doc["counterfactual"] = to_json(*e.counterfactual);
  return doc;
}

}  // namespace feasiflow::analysis
