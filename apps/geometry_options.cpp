#include "apps/geometry_options.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <tuple>
#include <vector>

#include "apps/number_checks.h"
#include "common/input_error.h"
#include "geometry/geometry_options_json.h"

namespace feasiflow::apps {

namespace {

// The check of a geometry option: the range model.json's geometry takes too.
CLI::Validator range_of(const std::string& key) {
  const geometry::GeometryOptionRange r = geometry::geometry_option_range(key);
  return real_number(r.min, r.max);
}

}  // namespace

void add_contact_options(CLI::App* sub, geometry::ContactOptions& contact) {
  sub->add_option("--max-gap-mm", contact.max_gap_mm,
                  "largest gap of a contact (mm); raise it to count clearance fits as contacts")
      ->check(range_of("max_gap_mm"))->capture_default_str();
  sub->add_option("--max-angle-deg", contact.max_angle_deg,
                  "largest deviation from anti-parallel normals of a contact between planar faces (degrees)")
      ->check(range_of("max_angle_deg"))->capture_default_str();
  sub->add_option("--max-curved-angle-deg", contact.max_curved_angle_deg,
                  "the same between the facets of a curved patch and what it touches: about a tessellation step (degrees)")
      ->check(range_of("max_curved_angle_deg"))->capture_default_str();
}

void add_geometry_options(CLI::App* sub, geometry::GeometryOptions& options, bool with_distances) {
  add_contact_options(sub, options.contact);
  if (!with_distances) return;
  sub->add_option("--radius-mm", options.distance.radius_mm, "surface pairs farther apart than this get no distance edge (mm)")
      ->check(range_of("radius_mm"))->capture_default_str();
  sub->add_option("--spacing-mm", options.distance.sample_spacing_mm, "spacing of the point samples used for surface distances (mm)")
      ->check(range_of("sample_spacing_mm"))->capture_default_str();
}

geometry::GeometryOptions model_geometry(const CLI::App* sub, const geometry::GeometryOptions& given, const geometry::GeometryOptions& model) {
  const std::vector<std::tuple<const char*, double, double>> options{
      {"--max-gap-mm", given.contact.max_gap_mm, model.contact.max_gap_mm},
      {"--max-angle-deg", given.contact.max_angle_deg, model.contact.max_angle_deg},
      {"--max-curved-angle-deg", given.contact.max_curved_angle_deg, model.contact.max_curved_angle_deg},
      {"--radius-mm", given.distance.radius_mm, model.distance.radius_mm},
      {"--spacing-mm", given.distance.sample_spacing_mm, model.distance.sample_spacing_mm}};
  for (const auto& [flag, value, trained] : options) {
    const CLI::Option* option = sub->get_option_no_throw(flag);
    if (option != nullptr && option->count() > 0 && value != trained) {
      throw common::InputError(flag, "", fmt::format("{} differs from the {} the model's embeddings were made with (model.json: geometry); "
                                                     "its scores mean nothing for other geometry",
                                                     value, trained));
    }
  }
  geometry::GeometryOptions out = model;
  out.with_distances = given.with_distances;
  return out;
}

void log_geometry_warnings(const geometry::AssemblyGeometry& geometry) {
  for (const std::string& w : geometry.warnings) spdlog::warn("{}: {}", geometry.name, w);
}

}  // namespace feasiflow::apps
