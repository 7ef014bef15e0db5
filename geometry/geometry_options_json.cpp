#include "geometry/geometry_options_json.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "common/input_error.h"

namespace feasiflow::geometry {

namespace {

struct Field {
  std::string key;
  double* value;
  GeometryOptionRange range;
};

// The recorded fields, by group, with the values that make sense (the CLI's options take the same).
std::vector<std::pair<std::string, std::vector<Field>>> fields(GeometryOptions& o) {
  return {{"contact",
           {{"max_gap_mm", &o.contact.max_gap_mm, {0.0, 100.0}},
            {"max_angle_deg", &o.contact.max_angle_deg, {0.0, 90.0}},
            {"max_curved_angle_deg", &o.contact.max_curved_angle_deg, {0.0, 90.0}},
            {"min_area_mm2", &o.contact.min_area_mm2, {0.0, 1e6}}}},
          {"distance",
           {{"radius_mm", &o.distance.radius_mm, {0.0, 1e5}},
            {"sample_spacing_mm", &o.distance.sample_spacing_mm, {0.1, 1e3}},
            {"max_samples_per_surface", &o.distance.max_samples_per_surface, {1.0, 1e6}}}}};
}

}  // namespace

nlohmann::json geometry_options_to_json(const GeometryOptions& options) {
  GeometryOptions copy = options;
  nlohmann::json doc = nlohmann::json::object();
  for (const auto& [group, values] : fields(copy)) {
    for (const Field& f : values) doc[group][f.key] = *f.value;
  }
  return doc;
}

bool same_geometry_options(const GeometryOptions& a, const GeometryOptions& b) {
  GeometryOptions copy_a = a, copy_b = b;
  const auto fields_a = fields(copy_a), fields_b = fields(copy_b);
  for (std::size_t g = 0; g < fields_a.size(); ++g) {
    for (std::size_t k = 0; k < fields_a[g].second.size(); ++k) {
      if (*fields_a[g].second[k].value != *fields_b[g].second[k].value) return false;
    }
  }
  return true;
}

GeometryOptionRange geometry_option_range(const std::string& key) {
  GeometryOptions options;
  for (const auto& [group, values] : fields(options)) {
    for (const Field& f : values) {
      if (f.key == key) return f.range;
    }
  }
  throw std::invalid_argument("geometry_option_range: no option " + key);
}

GeometryOptions geometry_options_from_json(const nlohmann::json& doc, const std::string& file) {
  GeometryOptions options;
  if (!doc.is_object()) throw common::InputError(file, "geometry", "must be an object");
  auto known = fields(options);
  // Keys as named variables, not structured bindings: lambdas cannot capture those in C++17.
  for (const auto& group_item : doc.items()) {
    const std::string group = group_item.key();
    const nlohmann::json& g = group_item.value();
    const auto in = std::find_if(known.begin(), known.end(), [&](const auto& k) { return k.first == group; });
    if (in == known.end()) throw common::InputError(file, "geometry." + group, "unknown field (contact or distance)");
    if (!g.is_object()) throw common::InputError(file, "geometry." + group, "must be an object");
    for (const auto& key_item : g.items()) {
      const std::string key = key_item.key();
      const nlohmann::json& value = key_item.value();
      const std::string field = "geometry." + group + "." + key;
      const auto f = std::find_if(in->second.begin(), in->second.end(), [&](const Field& x) { return x.key == key; });
      if (f == in->second.end()) throw common::InputError(file, field, "unknown field");
      if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < f->range.min ||
          value.get<double>() > f->range.max) {
        std::ostringstream range;
        range << "must be a number from " << f->range.min << " to " << f->range.max;
        throw common::InputError(file, field, range.str());
      }
      *f->value = value.get<double>();
    }
  }
  return options;
}

}  // namespace feasiflow::geometry
