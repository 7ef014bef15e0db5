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

std::string to_string(CellKind cell) { return cell == CellKind::general ? "general" : "paper"; }

namespace {

json general_cell_to_json(const RobotConfig& c) {
  const GeneralCellConfig& g = c.general;
  const ParallelGripperConfig& j = g.gripper;
  return {{"cell", "general"},
          {"arms", g.arms},
          {"gripper",
           {{"stroke_min_mm", j.stroke_min_mm}, {"stroke_max_mm", j.stroke_max_mm}, {"pad_width_mm", j.pad_width_mm},
            {"pad_height_mm", j.pad_height_mm}, {"finger_thickness_mm", j.finger_thickness_mm}, {"finger_length_mm", j.finger_length_mm},
            {"palm_depth_mm", j.palm_depth_mm}, {"palm_height_mm", j.palm_height_mm}, {"antipodal_angle_deg", j.antipodal_angle_deg},
            {"grasp_spacing_mm", j.grasp_spacing_mm}, {"grasp_points", j.grasp_points}, {"roll_steps", j.roll_steps}}},
          {"suction", {{"enabled", g.suction.enabled}, {"cup_diameter_mm", g.suction.cup_diameter_mm}, {"tool_length_mm", g.suction.tool_length_mm}}},
          {"friction", g.friction},
          {"clearance_mm", g.clearance_mm},
          {"tilt_margin_deg", g.tilt_margin_deg},
          {"sphere_directions", g.sphere_directions},
          {"max_grasps_per_part", g.max_grasps_per_part},
          {"fastener_types", g.fastener_types},
          {"touch_tolerance_mm", c.touch_tolerance_mm},
          {"state_budget", c.state_budget},
          {"max_sequences", c.max_sequences}};
}

// Reads the fields of one JSON object against the defaults' object of the same shape: unknown
// fields and wrong kinds are refused by name, numbers checked against bounds a real cell never
// leaves (so that 1e308 mm fingers or a count that wraps around an int are refused, not planned).
class FieldReader {
 public:
  FieldReader(const json& doc, const json& defaults, std::string file, std::string where)
      : doc_(doc), file_(std::move(file)), where_(std::move(where)) {
    if (!doc.is_object()) throw InputError(file_, where_.empty() ? "" : where_.substr(0, where_.size() - 1), "expected a JSON object");
    for (const auto& [key, value] : doc.items()) {
      if (!defaults.contains(key)) throw InputError(file_, where_ + key, "unknown field");
      const json& d = defaults.at(key);
      const bool same_kind = (d.is_number() && value.is_number()) || (d.is_array() && value.is_array()) ||
                             (d.is_boolean() && value.is_boolean()) || (d.is_object() && value.is_object()) ||
                             (d.is_string() && value.is_string());
      if (!same_kind) throw InputError(file_, where_ + key, std::string("expected ") + d.type_name());
    }
  }
  bool has(const char* key) const { return doc_.contains(key); }
  const json& at(const char* key) const { return doc_.at(key); }
  std::string field(const char* key) const { return where_ + key; }
  const std::string& file() const { return file_; }

  void number(const char* key, double& out, double lo, double hi) const {
    if (!has(key)) return;
    out = at(key).get<double>();
    if (!(out >= lo && out <= hi)) throw InputError(file_, field(key), fmt::format("must be in [{}, {}]", lo, hi));
  }
  template <typename Integer>
  void integer(const char* key, Integer& out, long long lo, long long hi) const {
    if (!has(key)) return;
    const json& v = at(key);
    if (!v.is_number_integer()) throw InputError(file_, field(key), "expected an integer");
    const auto range_error = [&] { return InputError(file_, field(key), fmt::format("must be an integer in [{}, {}]", lo, hi)); };
    if (v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(hi)) throw range_error();
    const long long x = v.get<long long>();
    if (x < lo || x > hi) throw range_error();
    out = static_cast<Integer>(x);
  }
  void boolean(const char* key, bool& out) const {
    if (has(key)) out = at(key).get<bool>();
  }
  void strings(const char* key, std::vector<std::string>& out) const {
    if (!has(key)) return;
    out.clear();
    for (const json& v : at(key)) {
      if (!v.is_string()) throw InputError(file_, field(key), "entries must be strings");
      out.push_back(v.get<std::string>());
    }
  }

 private:
  const json& doc_;
  std::string file_, where_;
};

constexpr double kMaxLengthMm = 10000.0;  // 10 m

void read_search_limits(const FieldReader& r, RobotConfig& c) {
  r.number("touch_tolerance_mm", c.touch_tolerance_mm, 0.0, 100.0);
  r.integer("state_budget", c.state_budget, 1, 1000000000);
  r.integer("max_sequences", c.max_sequences, 1, 10000000);
}

RobotConfig parse_general_cell(const json& doc, const std::string& file) {
  RobotConfig c;
  c.cell = CellKind::general;
  const json defaults = general_cell_to_json(c);
  const FieldReader r(doc, defaults, file, "");
  GeneralCellConfig& g = c.general;
  r.integer("arms", g.arms, 1, 8);
  if (r.has("gripper")) {
    const FieldReader j(r.at("gripper"), defaults.at("gripper"), file, "gripper.");
    ParallelGripperConfig& p = g.gripper;
    j.number("stroke_min_mm", p.stroke_min_mm, 0.0, kMaxLengthMm);
    j.number("stroke_max_mm", p.stroke_max_mm, 0.0, kMaxLengthMm);
    if (p.stroke_max_mm < p.stroke_min_mm) throw InputError(file, "gripper.stroke_max_mm", "must be at least stroke_min_mm");
    j.number("pad_width_mm", p.pad_width_mm, 0.1, kMaxLengthMm);
    j.number("pad_height_mm", p.pad_height_mm, 0.1, kMaxLengthMm);
    j.number("finger_thickness_mm", p.finger_thickness_mm, 0.1, kMaxLengthMm);
    j.number("finger_length_mm", p.finger_length_mm, 0.1, kMaxLengthMm);
    j.number("palm_depth_mm", p.palm_depth_mm, 0.1, kMaxLengthMm);
    j.number("palm_height_mm", p.palm_height_mm, 0.1, kMaxLengthMm);
    j.number("antipodal_angle_deg", p.antipodal_angle_deg, 0.0, 45.0);
    j.number("grasp_spacing_mm", p.grasp_spacing_mm, 0.5, kMaxLengthMm);
    j.integer("grasp_points", p.grasp_points, 1, 64);
    j.integer("roll_steps", p.roll_steps, 1, 64);
  }
  if (r.has("suction")) {
    const FieldReader s(r.at("suction"), defaults.at("suction"), file, "suction.");
    s.boolean("enabled", g.suction.enabled);
    s.number("cup_diameter_mm", g.suction.cup_diameter_mm, 1.0, kMaxLengthMm);
    s.number("tool_length_mm", g.suction.tool_length_mm, 1.0, kMaxLengthMm);
  }
  r.number("friction", g.friction, 0.0, 10.0);
  r.number("clearance_mm", g.clearance_mm, 0.0, 100.0);
  r.number("tilt_margin_deg", g.tilt_margin_deg, 0.0, 45.0);
  r.integer("sphere_directions", g.sphere_directions, 0, 4096);
  r.integer("max_grasps_per_part", g.max_grasps_per_part, 1, 4096);
  r.strings("fastener_types", g.fastener_types);
  read_search_limits(r, c);
  if (c.touch_tolerance_mm > g.clearance_mm) throw InputError(file, "touch_tolerance_mm", "must not exceed clearance_mm");
  return c;
}

}  // namespace

json robot_config_to_json(const RobotConfig& c) {
  if (c.cell == CellKind::general) return general_cell_to_json(c);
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
  if (doc.contains("cell")) {
    const json& cell = doc.at("cell");
    if (cell == "general") return parse_general_cell(doc, file);
    if (cell != "paper") throw InputError(file, "cell", "expected \"paper\" or \"general\"");
  }
  RobotConfig c;
  json defaults = robot_config_to_json(c);
  defaults["grasp_spacing_mm"] = c.grasp_spacing_mm;
  defaults["cell"] = "paper";
  const FieldReader r(doc, defaults, file, "");
  r.number("finger_thickness_mm", c.finger_thickness_mm, 0.0, kMaxLengthMm);
  r.number("finger_width_mm", c.finger_width_mm, 0.0, kMaxLengthMm);
  r.number("finger_depth_mm", c.finger_depth_mm, 0.0, kMaxLengthMm);
  r.number("finger_height_mm", c.finger_height_mm, 0.0, kMaxLengthMm);
  r.number("grasp_spacing_mm", c.grasp_spacing_mm, 0.0, kMaxLengthMm);
  if (c.grasp_spacing_mm > 0.0 && c.grasp_spacing_mm < 1.0) throw InputError(file, "grasp_spacing_mm", "must be 0 (off) or at least 1 mm");
  r.number("approach_length_mm", c.approach_length_mm, 0.0, kMaxLengthMm);
  r.integer("holding_limit", c.holding_limit, 0, 64);
  r.boolean("table_holds_parts", c.table_holds_parts);
  r.integer("contacts_to_fasten", c.contacts_to_fasten, 1, 64);
  read_search_limits(r, c);
  if (r.has("grasp_offsets")) {
    c.grasp_offsets.clear();
    for (const json& v : r.at("grasp_offsets")) {
      if (!v.is_number() || v.get<double>() < -0.5 || v.get<double>() > 0.5) {
        throw InputError(file, "grasp_offsets", "entries must be numbers in [-0.5, 0.5]");
      }
      c.grasp_offsets.push_back(v.get<double>());
    }
    if (c.grasp_offsets.empty()) throw InputError(file, "grasp_offsets", "needs at least one grasp");
  }
  if (r.has("approach_directions")) {
    c.approach_directions.clear();
    for (const json& v : r.at("approach_directions")) {
      try {
        c.approach_directions.push_back(approach_direction_from_string(v.is_string() ? v.get<std::string>() : ""));
      } catch (const std::invalid_argument&) {
        throw InputError(file, "approach_directions", "entries must be \"top\", \"axial\" or \"lateral\"");
      }
    }
    if (c.approach_directions.empty()) throw InputError(file, "approach_directions", "needs at least one direction");
  }
  r.strings("bracket_types", c.bracket_types);
  return c;
}

RobotConfig read_robot_config(const std::filesystem::path& file) {
  return parse_robot_config(common::read_json_file(file, "robot config"), file.string());
}

RobotConfig robot_config_named(const std::string& name_or_file) {
  if (name_or_file == "paper") return RobotConfig{};
  if (name_or_file == "general") {
    RobotConfig c;
    c.cell = CellKind::general;
    return c;
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(name_or_file, ec)) {
    throw common::InputError(name_or_file, "--robot", std::string(std::filesystem::is_directory(name_or_file, ec) ? "is a folder" : "no such file") +
                                                          ": give paper, general or a robot.json");
  }
  return read_robot_config(name_or_file);
}

}  // namespace feasiflow::graph
