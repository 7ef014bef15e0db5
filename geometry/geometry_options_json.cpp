#include "geometry/geometry_options_json.h"

#include <cmath>
#include <utility>
#include <vector>

#include "common/input_error.h"

namespace feasiflow::geometry {

namespace {

// The recorded fields, by group and key.
std::vector<std::pair<std::string, std::vector<std::pair<std::string, double*>>>> fields(GeometryOptions& o) {
  return {{"contact",
           {{"max_gap_mm", &o.contact.max_gap_mm},
            {"max_angle_deg", &o.contact.max_angle_deg},
            {"max_curved_angle_deg", &o.contact.max_curved_angle_deg},
            {"min_area_mm2", &o.contact.min_area_mm2}}},
          {"distance",
           {{"radius_mm", &o.distance.radius_mm},
            {"sample_spacing_mm", &o.distance.sample_spacing_mm},
            {"max_samples_per_surface", &o.distance.max_samples_per_surface}}}};
}

}  // namespace

nlohmann::json geometry_options_to_json(const GeometryOptions& options) {
  GeometryOptions copy = options;
  nlohmann::json doc = nlohmann::json::object();
  for (const auto& [group, values] : fields(copy)) {
    for (const auto& [key, value] : values) doc[group][key] = *value;
  }
  return doc;
}

GeometryOptions geometry_options_from_json(const nlohmann::json& doc, const std::string& file) {
  GeometryOptions options;
  if (!doc.is_object()) throw common::InputError(file, "geometry", "must be an object");
  for (const auto& [group, values] : fields(options)) {
    if (!doc.contains(group)) continue;
    const nlohmann::json& g = doc[group];
    if (!g.is_object()) throw common::InputError(file, "geometry." + group, "must be an object");
    for (const auto& [key, value] : values) {
      if (!g.contains(key)) continue;
      const std::string field = "geometry." + group + "." + key;
      if (!g[key].is_number() || !std::isfinite(g[key].get<double>()) || g[key].get<double>() < 0.0) {
        throw common::InputError(file, field, "must be a finite number ≥ 0");
      }
      *value = g[key].get<double>();
    }
  }
  return options;
}

}  // namespace feasiflow::geometry
