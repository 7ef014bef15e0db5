// Diagnosis: the planner's blocking reasons beside the parts the gradient map blames.
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "analysis/gradient_map.h"

namespace feasiflow::analysis {

struct BlockingReason {
  std::string part;                // the part that could not be added
  std::string constraint;          // not_connected, part_collision, gripper_collision, …
  std::vector<std::string> parts;  // the parts involved
};

// The reasons for the first deepest partial sequence, from a design's label.reasons (an array per
// partial sequence) or from plan_to_json's "reasons" ({"blocked": [...]}); empty when there are none.
std::vector<BlockingReason> blocking_reasons(const nlohmann::json& reasons);

struct Diagnosis {
  std::string most_blamed;          // the part with the largest sensitivity
  std::set<std::string> named;      // every part the reasons name
  bool agree = false;               // most_blamed ∈ named
};

Diagnosis diagnose(const GradientMap& map, const std::vector<BlockingReason>& reasons);

}  // namespace feasiflow::analysis
