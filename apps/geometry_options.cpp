#include "apps/geometry_options.h"

#include <spdlog/spdlog.h>

#include "apps/number_checks.h"

namespace feasiflow::apps {

void add_contact_options(CLI::App* sub, geometry::ContactOptions& contact) {
  sub->add_option("--max-gap-mm", contact.max_gap_mm,
                  "largest gap of a contact (mm); raise it to count clearance fits as contacts")
      ->check(real_number(0.0, 100.0))->capture_default_str();
  sub->add_option("--max-angle-deg", contact.max_angle_deg,
                  "largest deviation from anti-parallel normals of a contact between planar faces (degrees)")
      ->check(real_number(0.0, 90.0))->capture_default_str();
  sub->add_option("--max-curved-angle-deg", contact.max_curved_angle_deg,
                  "the same between the facets of a curved patch and what it touches: about a tessellation step (degrees)")
      ->check(real_number(0.0, 90.0))->capture_default_str();
}

void add_geometry_options(CLI::App* sub, geometry::GeometryOptions& options, bool with_distances) {
  add_contact_options(sub, options.contact);
  if (!with_distances) return;
  sub->add_option("--radius-mm", options.distance.radius_mm, "surface pairs farther apart than this get no distance edge (mm)")
      ->check(real_number(0.0, 1e5))->capture_default_str();
  sub->add_option("--spacing-mm", options.distance.sample_spacing_mm, "spacing of the point samples used for surface distances (mm)")
      ->check(real_number(0.1, 1e3))->capture_default_str();
}

void log_geometry_warnings(const geometry::AssemblyGeometry& geometry) {
  for (const std::string& w : geometry.warnings) spdlog::warn("{}: {}", geometry.name, w);
}

}  // namespace feasiflow::apps
