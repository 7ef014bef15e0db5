// RobotConfig: the dual-arm cell the planner checks against, read from JSON. Every field has a
// documented default, so an empty object {} is the default cell.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/part_types.h"

namespace feasiflow::graph {

// The straight approaches a robot config allows: from above, sliding along the part's longer
// horizontal axis (both ways), or along the other horizontal axis (both ways).
enum class ApproachDirection { top, axial, lateral };
std::string to_string(ApproachDirection direction);  // "top", "axial", "lateral"
// Throws std::invalid_argument for any other name.
ApproachDirection approach_direction_from_string(const std::string& name);

struct RobotConfig {
  // Parallel-jaw fingers: plates pressed against two opposite sides of the part-frame bounding box,
  // across its shorter horizontal side (both sides when they are equal).
  double finger_thickness_mm = 10.0;  // plate thickness, away from the gripped face
  double finger_width_mm = 20.0;      // along the gripped face, horizontally
  double finger_depth_mm = 25.0;      // how far the plate reaches down from the part's top
  double finger_height_mm = 60.0;     // how far the plate reaches up from the part's top (to the palm)
  // Grasp positions along the part's longer horizontal side, as fractions of its length from the
  // centre (0 = centre); positions whose finger would overhang the part are dropped.
  std::vector<double> grasp_offsets = {0.0};
  // More grasp positions for long real parts (where the centre may be a joint): every this many mm
  // along the longer side, both ways from the centre (16 at most each way), where the finger does
  // not overhang (0: only grasp_offsets).
  double grasp_spacing_mm = 0.0;
  // Straight approaches to the final pose.
  std::vector<ApproachDirection> approach_directions = {ApproachDirection::top, ApproachDirection::axial, ApproachDirection::lateral};
  double approach_length_mm = 150.0;
  double touch_tolerance_mm = 0.2;    // overlaps up to this depth count as touching
  // The second arm holds parts that are placed but not yet fastened: at most this many at once.
  int holding_limit = 1;
  // A placed part is fastened when it is the first part (on the fixture), or a bracket touching a
  // fastened part, or a part touching a fastened bracket, or a part touching at least this many
  // fastened parts.
  int contacts_to_fasten = 2;
  // Parts lying on the table are stable and need no holding (they count as fastened).
  bool table_holds_parts = true;
  std::vector<std::string> bracket_types = common::builtin_part_catalog().fastening_names();
  // Search limits: states visited before the answer is "unknown"; sequences listed at most.
  long state_budget = 1L << 22;
  long max_sequences = 10000;
};

// Reads a robot config file; missing fields keep their defaults. Throws InputError naming the file
// and field for unknown fields, wrong types and out-of-range values.
RobotConfig read_robot_config(const std::filesystem::path& file);
RobotConfig parse_robot_config(const nlohmann::json& doc, const std::string& file);
nlohmann::json robot_config_to_json(const RobotConfig& config);

}  // namespace feasiflow::graph
