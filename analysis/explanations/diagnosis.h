// Diagnosis: the planner's blocking reasons beside the parts the gradient map blames.
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "analysis/explanations/gradient_map.h"
#include "graph/planner/assembly_planner.h"

namespace feasiflow::analysis {

// The planner's reasons for the first deepest partial sequence, from a design's label.reasons (an
// array per partial sequence) or from plan_to_json's "reasons" ({"blocked": [...]}); empty when
// there are none. Entries whose constraint the planner does not name are left out.
std::vector<graph::BlockedPart> blocking_reasons(const nlohmann::json& reasons);

struct Diagnosis {
  // The part whose translation changes the model's score most (largest |∂score/∂(x, y)|); by the largest
  // sensitivity when the map has no translation gradients. Why translation: on the infeasible test
  // designs the planner's reasons name it more often than the part of largest feature sensitivity
  // (docs/decisions/diagnosis-by-sensitivity.md).
  std::string most_blamed;
  std::set<std::string> named;      // every part the reasons name
  bool agree = false;               // most_blamed ∈ named
};

Diagnosis diagnose(const GradientMap& map, const std::vector<graph::BlockedPart>& reasons);

}  // namespace feasiflow::analysis
