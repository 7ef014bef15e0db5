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
// there are none. Throws std::invalid_argument for a constraint the planner does not name.
std::vector<graph::BlockedPart> blocking_reasons(const nlohmann::json& reasons);

struct Diagnosis {
  // The part whose translation changes log q most (largest |∂log q/∂(x, y)|); by the largest
  // sensitivity when the map has no translation gradients. Why translation: on the infeasible test
  // designs it was named by the planner's reasons more often than the part of largest feature
  // sensitivity (67 % and 75 % against 59 % and 67 % with two paper-size models, 62 % against 41 %
  // with samples/data/model; chance 58 % and 49 %; README).
  std::string most_blamed;
  std::set<std::string> named;      // every part the reasons name
  bool agree = false;               // most_blamed ∈ named
};

Diagnosis diagnose(const GradientMap& map, const std::vector<graph::BlockedPart>& reasons);

}  // namespace feasiflow::analysis
