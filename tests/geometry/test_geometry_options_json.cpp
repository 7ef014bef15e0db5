#include <gtest/gtest.h>

#include "common/input_error.h"
#include "geometry/geometry_options_json.h"

namespace feasiflow {
namespace {

TEST(GeometryOptionsJson, RoundTripsEveryOption) {
  geometry::GeometryOptions options;
  options.contact.max_gap_mm = 1.5;
  options.contact.max_angle_deg = 3.0;
  options.contact.max_curved_angle_deg = 9.0;
  options.contact.min_area_mm2 = 2.0;
  options.distance.radius_mm = 80.0;
  options.distance.sample_spacing_mm = 7.5;
  options.distance.max_samples_per_surface = 300;
  const nlohmann::json doc = geometry::geometry_options_to_json(options);
  EXPECT_EQ(geometry::geometry_options_to_json(geometry::geometry_options_from_json(doc, "model.json")), doc);
  EXPECT_TRUE(geometry::same_geometry_options(geometry::geometry_options_from_json(doc, "model.json"), options));
  geometry::GeometryOptions other = options;
  other.distance.max_samples_per_surface = 301;
  EXPECT_FALSE(geometry::same_geometry_options(other, options));
}

// A key in the wrong place or misspelt would be taken as absent and the default used silently.
TEST(GeometryOptionsJson, RefusesUnknownFieldsAndValuesOutOfRangeByName) {
  const auto refused = [](const std::string& text, const std::string& field) {
    try {
      geometry::geometry_options_from_json(nlohmann::json::parse(text), "model.json");
      ADD_FAILURE() << text << " was taken";
    } catch (const common::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("model.json: " + field), std::string::npos) << e.what();
    }
  };
  refused(R"({"radius_mm": 10})", "geometry.radius_mm: unknown field");
  refused(R"({"distance": {"radius": 10}})", "geometry.distance.radius: unknown field");
  refused(R"({"distance": {"radius_mm": -1}})", "geometry.distance.radius_mm: must be a number from 0 to 100000");
  refused(R"({"distance": {"sample_spacing_mm": 0}})", "geometry.distance.sample_spacing_mm: must be a number from 0.1 to 1000");
  refused(R"({"contact": {"max_angle_deg": 91}})", "geometry.contact.max_angle_deg");
  refused(R"({"contact": {"max_gap_mm": "1"}})", "geometry.contact.max_gap_mm");
  refused(R"({"contact": 3})", "geometry.contact: must be an object");
  EXPECT_EQ(geometry::geometry_option_range("max_gap_mm").max, 100.0);
}

}  // namespace
}  // namespace feasiflow
