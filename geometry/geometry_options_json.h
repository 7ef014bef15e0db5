// geometry_options_json: the options that decide a design's contacts and surface distances, as
// JSON — what a model records of the geometry its embeddings were made with (model.json
// "geometry"), so that a design is scored with the same.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "geometry/assembly_geometry.h"

namespace feasiflow::geometry {

// {"contact": {"max_gap_mm", "max_angle_deg", "max_curved_angle_deg", "min_area_mm2"},
//  "distance": {"radius_mm", "sample_spacing_mm", "max_samples_per_surface"}}.
nlohmann::json geometry_options_to_json(const GeometryOptions& options);

// Reads what geometry_options_to_json writes; a key absent keeps its default. Throws
// InputError(file, "geometry.<group>.<key>", …) for an unknown group or key and for a value that
// is not a number in its range (geometry_option_range).
GeometryOptions geometry_options_from_json(const nlohmann::json& doc, const std::string& file);

// Whether a and b make the same geometry: every recorded option equal.
bool same_geometry_options(const GeometryOptions& a, const GeometryOptions& b);

struct GeometryOptionRange {
  double min = 0.0, max = 0.0;
};

// The values an option takes, by its key ("max_gap_mm", "radius_mm"…): the same for model.json
// and the CLI.
GeometryOptionRange geometry_option_range(const std::string& key);

}  // namespace feasiflow::geometry
