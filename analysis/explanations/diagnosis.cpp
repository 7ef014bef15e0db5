#include "analysis/explanations/diagnosis.h"

#include <algorithm>
#include <optional>

namespace feasiflow::analysis {

std::vector<graph::BlockedPart> blocking_reasons(const nlohmann::json& reasons) {
  const nlohmann::json* per_partial = nullptr;
  if (reasons.is_array()) per_partial = &reasons;
  if (reasons.is_object() && reasons.contains("blocked") && reasons["blocked"].is_array()) per_partial = &reasons["blocked"];
  std::vector<graph::BlockedPart> out;
  if (!per_partial || per_partial->empty() || !(*per_partial)[0].is_array()) return out;
  for (const auto& b : (*per_partial)[0]) {
    // Label reasons are free form: an entry without a constraint the planner names is not a reason.
    const std::optional<graph::Constraint> c = graph::constraint_from_string(b.is_object() ? b.value("constraint", "") : "");
    if (!c) continue;
    graph::BlockedPart r{b.value("part", ""), *c, {}};
    for (const auto& p : b.value("parts", nlohmann::json::array())) r.parts.push_back(p.get<std::string>());
    out.push_back(r);
  }
  return out;
}

Diagnosis diagnose(const GradientMap& map, const std::vector<graph::BlockedPart>& reasons) {
  Diagnosis d;
  if (!map.parts.empty()) {
    const auto steepest = std::max_element(map.parts.begin(), map.parts.end(), [](const PartAttribution& a, const PartAttribution& b) {
      return a.score_per_mm.norm() < b.score_per_mm.norm();
    });
    d.most_blamed = steepest->score_per_mm.norm() > 0.0 ? steepest->id : map.parts[static_cast<std::size_t>(parts_by_sensitivity(map).front())].id;
  }
  for (const auto& r : reasons) {
    d.named.insert(r.part);
    d.named.insert(r.parts.begin(), r.parts.end());
  }
  d.agree = d.named.count(d.most_blamed) > 0;
  return d;
}

}  // namespace feasiflow::analysis
