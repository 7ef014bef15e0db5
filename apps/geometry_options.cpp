#include "apps/geometry_options.h"

#include <spdlog/spdlog.h>

namespace feasiflow::apps {

void add_geometry_options(CLI::App* sub, geometry::GeometryOptions& options, bool with_distances) {
  sub->add_option("--max-gap-mm", options.contact.max_gap_mm,
                  "largest plane gap of a contact (mm); raise it to count clearance fits as contacts")
      ->check(CLI::Range(0.0, 100.0))->capture_default_str();
  sub->add_option("--max-angle-deg", options.contact.max_angle_deg,
                  "largest deviation from anti-parallel normals of a contact (degrees)")
      ->check(CLI::Range(0.0, 90.0))->capture_default_str();
  if (!with_distances) return;
  sub->add_option("--radius-mm", options.distance.radius_mm, "surface pairs farther apart than this get no distance edge (mm)")
      ->check(CLI::Range(0.0, 1e5))->capture_default_str();
  sub->add_option("--spacing-mm", options.distance.sample_spacing_mm, "spacing of the point samples used for surface distances (mm)")
      ->check(CLI::Range(0.1, 1e3))->capture_default_str();
}

void log_geometry_warnings(const geometry::AssemblyGeometry& geometry) {
  for (const std::string& w : geometry.warnings) spdlog::warn("{}: {}", geometry.name, w);
}

}  // namespace feasiflow::apps
