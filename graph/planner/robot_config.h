// RobotConfig: the robot cell the planner checks against, read from JSON. Two kinds of cell:
//  paper    the paper's special cell (the default, and the one of every data set made before the
//           general cell existed): a dual-arm robot building fastened profile frames — box grasps
//           across a part's shorter side, five straight approaches, parts fastened by brackets or by
//           touching enough fastened parts, the second arm holding the rest;
//  general  a pick-and-place cell for the physical world: gravity and Coulomb friction decide what
//           stands, parts come in along any free direction, antipodal parallel-jaw (or suction)
//           grasps with the gripper's bodies checked, clearance fits, fixtures (GeneralCellConfig).
// Every field has a documented default, so {} is the paper cell and {"cell": "general"} the
// general one (samples/data/robots/ holds both, every knob written out).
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

enum class CellKind { paper, general };
std::string to_string(CellKind cell);  // "paper", "general"

// The parallel-jaw gripper of the general cell. Its frame at a grasp: x the pinch axis (the two
// pads press along ±x on faces w apart), z the approach axis (from the palm to the fingertips), y
// = z × x. Pads are centred on the grasp point; each finger is a box behind its pad; the palm (with
// the wrist) a box behind the fingers, as wide as the widest opening.
struct ParallelGripperConfig {
  double stroke_min_mm = 0.0;          // the narrowest opening: faces closer than this cannot be pinched
  double stroke_max_mm = 100.0;        // the widest opening
  double pad_width_mm = 20.0;          // along y
  double pad_height_mm = 20.0;         // along z; the fingertip lies half of it past the grasp point
  double finger_thickness_mm = 8.0;    // along x, behind the pad
  double finger_length_mm = 60.0;      // along z, from the fingertip to the palm
  double palm_depth_mm = 40.0;         // along y
  double palm_height_mm = 80.0;        // along z: the palm and the wrist above it
  double antipodal_angle_deg = 5.0;    // pinched faces anti-parallel within this
  double grasp_spacing_mm = 10.0;      // grasp points on a pair of faces every this many mm
  int grasp_points = 4;                // per pair of faces at most, nearest the part's centre of mass first
  int roll_steps = 8;                  // approach axes about the pinch axis, evenly spaced
};

// An optional suction cup: a flat face that holds a disc of its diameter can be picked by it.
struct SuctionConfig {
  bool enabled = true;
  double cup_diameter_mm = 30.0;
  double tool_length_mm = 120.0;       // the cup and the tool behind it, along the face normal
};

struct GeneralCellConfig {
  // One arm places each part; each further arm may stay holding a part it placed until the parts
  // under it make it stand (at most arms − 1 held at once). The finished assembly stands by itself.
  int arms = 1;
  ParallelGripperConfig gripper;
  SuctionConfig suction;
  double friction = 0.5;               // Coulomb coefficient at every contact, the table included
  // Faces of different parts this far apart or less (anti-parallel, overlapping) are in contact:
  // clearance fits bear load and guide an insertion, and a part this close above a support rests
  // on it.
  double clearance_mm = 2.0;
  // Equilibrium must hold with gravity tilted by this angle towards any of eight horizontal
  // directions: a pencil on its tip balances exactly, and no engineer calls it stable.
  double tilt_margin_deg = 3.0;
  // Insertion directions tried besides the axes and those the contacts' normals allow: this many
  // spread over the sphere.
  int sphere_directions = 64;
  int max_grasps_per_part = 96;
  // Parts of these catalog types fasten whatever they touch (bolted brackets): such a joint takes
  // any force and torque.
  std::vector<std::string> fastener_types = common::builtin_part_catalog().fastening_names();
};

struct RobotConfig {
  CellKind cell = CellKind::paper;
  // The paper cell's fields, from here to bracket_types (touch_tolerance_mm and the search limits
  // are both cells').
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
  GeneralCellConfig general;  // the general cell's fields
};

// Reads a robot config file; missing fields keep their defaults. Throws InputError naming the file
// and field for unknown fields (a paper-cell field in a general cell too), wrong types and
// out-of-range values.
RobotConfig read_robot_config(const std::filesystem::path& file);
// "paper" or "general": that cell with its defaults; anything else is a file for read_robot_config.
RobotConfig robot_config_named(const std::string& name_or_file);
RobotConfig parse_robot_config(const nlohmann::json& doc, const std::string& file);
nlohmann::json robot_config_to_json(const RobotConfig& config);

}  // namespace feasiflow::graph
