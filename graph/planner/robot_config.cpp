#include "graph/planner/robot_config.h"

#include <fmt/format.h>

#include <fstream>
#include <stdexcept>

#include "common/input_error.h"
#include "common/json_file.h"

namespace feasiflow::graph {

using common::InputError;
using nlohmann::json;

std::string to_string(ApproachDirection direction) {
  switch (direction) {
    case ApproachDirection::top: return "top";
    case ApproachDirection::axial: return "axial";
    case ApproachDirection::lateral: break;
  }
  return "lateral";
}

ApproachDirection approach_direction_from_string(const std::string& name) {
  for (ApproachDirection d : {ApproachDirection::top, ApproachDirection::axial, ApproachDirection::lateral}) {
    if (to_string(d) == name) return d;
  }
  throw std::invalid_argument("approach directions are \"top\", \"axial\" or \"lateral\"");
}

json robot_config_to_json(const RobotConfig& c) {
  std::vector<std::string> directions;
  for (ApproachDirection d : c.approach_directions) directions.push_back(to_string(d));
  json doc = {{"finger_thickness_mm", c.finger_thickness_mm}, {"finger_width_mm", c.finger_width_mm},
          {"finger_depth_mm", c.finger_depth_mm},         {"finger_height_mm", c.finger_height_mm},
          {"grasp_offsets", c.grasp_offsets},             {"approach_directions", directions},
          {"approach_length_mm", c.approach_length_mm},   {"touch_tolerance_mm", c.touch_tolerance_mm},
          {"holding_limit", c.holding_limit},             {"contacts_to_fasten", c.contacts_to_fasten},
          {"table_holds_parts", c.table_holds_parts},
          {"bracket_types", c.bracket_types},             {"state_budget", c.state_budget},
          {"max_sequences", c.max_sequences}};
  // Written only when set, so that configs (and the data sets that store them) made before the
  // field existed compare equal to today's defaults.
  if (c.grasp_spacing_mm > 0.0) doc["grasp_spacing_mm"] = c.grasp_spacing_mm;
  return doc;
}

RobotConfig parse_robot_config(const json& doc, const std::string& file) {
  if (!doc.is_object()) throw InputError(file, "", "expected a JSON object");
  RobotConfig c;
  json defaults = robot_config_to_json(c);
  defaults["grasp_spacing_mm"] = c.grasp_spacing_mm;
  for (const auto& [key, value] : doc.items()) {
    if (!defaults.contains(key)) throw InputError(file, key, "unknown field");
    const json& d = defaults.at(key);
    const bool same_kind = (d.is_number() && value.is_number()) || (d.is_array() && value.is_array()) ||
                           (d.is_boolean() && value.is_boolean());
    if (!same_kind) throw InputError(file, key, std::string("expected ") + d.type_name());
  }
  // Bounds a real cell never leaves, so that an absurd value (1e308 mm fingers, a holding limit
  // that wraps around an int) is refused by name instead of breaking the planner.
  auto number = [&](const char* key, double& out, double lo, double hi) {
    if (!doc.contains(key)) return;
    out = doc.at(key).get<double>();
    if (!(out >= lo && out <= hi)) throw InputError(file, key, fmt::format("must be in [{}, {}]", lo, hi));
  };
  auto integer = [&](const char* key, auto& out, long long lo, long long hi) {
    if (!doc.contains(key)) return;
    const json& v = doc.at(key);
    if (!v.is_number_integer()) throw InputError(file, key, "expected an integer");
    const auto range_error = [&] { return InputError(file, key, fmt::format("must be an integer in [{}, {}]", lo, hi)); };
    if (v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(hi)) throw range_error();
    const long long x = v.get<long long>();
    if (x < lo || x > hi) throw range_error();
    out = static_cast<std::decay_t<decltype(out)>>(x);
  };
  constexpr double kMaxLengthMm = 10000.0;  // 10 m
  number("finger_thickness_mm", c.finger_thickness_mm, 0.0, kMaxLengthMm);
  number("finger_width_mm", c.finger_width_mm, 0.0, kMaxLengthMm);
  number("finger_depth_mm", c.finger_depth_mm, 0.0, kMaxLengthMm);
  number("finger_height_mm", c.finger_height_mm, 0.0, kMaxLengthMm);
  number("grasp_spacing_mm", c.grasp_spacing_mm, 0.0, kMaxLengthMm);
  if (c.grasp_spacing_mm > 0.0 && c.grasp_spacing_mm < 1.0) throw InputError(file, "grasp_spacing_mm", "must be 0 (off) or at least 1 mm");
  number("approach_length_mm", c.approach_length_mm, 0.0, kMaxLengthMm);
  number("touch_tolerance_mm", c.touch_tolerance_mm, 0.0, 100.0);
  integer("holding_limit", c.holding_limit, 0, 64);
  if (doc.contains("table_holds_parts")) c.table_holds_parts = doc.at("table_holds_parts").get<bool>();
  integer("contacts_to_fasten", c.contacts_to_fasten, 1, 64);
  integer("state_budget", c.state_budget, 1, 1000000000);
  integer("max_sequences", c.max_sequences, 1, 10000000);
  if (doc.contains("grasp_offsets")) {
    c.grasp_offsets.clear();
    for (const json& v : doc.at("grasp_offsets")) {
      if (!v.is_number() || v.get<double>() < -0.5 || v.get<double>() > 0.5) {
        throw InputError(file, "grasp_offsets", "entries must be numbers in [-0.5, 0.5]");
      }
      c.grasp_offsets.push_back(v.get<double>());
    }
    if (c.grasp_offsets.empty()) throw InputError(file, "grasp_offsets", "needs at least one grasp");
  }
  if (doc.contains("approach_directions")) {
    c.approach_directions.clear();
    for (const json& v : doc.at("approach_directions")) {
      try {
        c.approach_directions.push_back(approach_direction_from_string(v.is_string() ? v.get<std::string>() : ""));
      } catch (const std::invalid_argument&) {
        throw InputError(file, "approach_directions", "entries must be \"top\", \"axial\" or \"lateral\"");
      }
    }
    if (c.approach_directions.empty()) throw InputError(file, "approach_directions", "needs at least one direction");
  }
  if (doc.contains("bracket_types")) {
    c.bracket_types.clear();
    for (const json& v : doc.at("bracket_types")) {
      if (!v.is_string()) throw InputError(file, "bracket_types", "entries must be strings");
      c.bracket_types.push_back(v.get<std::string>());
    }
  }
  return c;
}

RobotConfig read_robot_config(const std::filesystem::path& file) {
  return parse_robot_config(common::read_json_file(file, "robot config"), file.string());
}

}  // namespace feasiflow::graph
