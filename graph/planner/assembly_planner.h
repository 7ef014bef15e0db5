// AssemblyPlanner: the feasibility oracle, for either robot cell (robot_config.h). Exhaustive
// search over assembly orders, memoised on the state, with geometry computed on the meshes.
// The paper cell: the state is (first part, set of placed parts); each part reaches its final pose
// along a straight approach, held by parallel-jaw fingers, and neither the part nor the fingers may
// hit a placed part on the way (touching allowed); the placed parts stay connected through
// contacts; the second arm holds at most RobotConfig::holding_limit unfastened parts. Pairwise
// blocking (part p along approach a hits part q; the fingers of grasp g hit q) is computed once per
// assembly and reused by the search.
// The general cell (general_cell_planner.h): the state is (placed parts, parts arms hold); a part
// comes in along a free straight path, gripper included, rests on the table or placed parts, and
// every state stands under gravity with friction unless arms hold what would move.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "geometry/assembly_geometry.h"
#include "graph/planner/robot_config.h"

namespace feasiflow::graph {

enum class PlanStatus { feasible, infeasible, unknown };
std::string to_string(PlanStatus status);  // "feasible", "infeasible", "unknown"

// Where a part comes from on its straight approach. The paper cell: from above, or from either end
// of its longer horizontal axis (axial) or of the other one (lateral). The general cell: along a
// direction (PlanStep::from), or placed by the cell as a fixture.
enum class Approach { top, plus_axial, minus_axial, plus_lateral, minus_lateral, direction, fixture };
// "top", "+axial", "-axial", "+lateral", "-lateral", "direction", "fixture"
std::string to_string(Approach approach);

// Why a part cannot be added to a partial assembly:
//  below_table        it reaches below the table by more than the touching tolerance;
//  no_grasp           the fingers do not fit it (it is shorter along its length than a finger is wide);
//  not_connected      it touches no placed part;
//  part_collision     along every approach the part itself hits a placed part;
//  gripper_collision  some approach is clear for the part, but the fingers of every grasp hit a placed part;
//  finger_hits_table  the only clear ways in have fingers below the table;
//  holding_limit      it could go in, but then more parts would be unfastened than the second arm holds;
// and in the general cell:
//  unsupported        it would rest on nothing: it touches neither the table nor a placed part;
//  unstable           it could go in, but then the parts named would move under gravity, even
//                     with the free arms holding what they may.
enum class Constraint { below_table, no_grasp, not_connected, part_collision, gripper_collision, finger_hits_table, holding_limit, unsupported, unstable };
std::string to_string(Constraint constraint);
// The constraint whose to_string is name, or nothing.
std::optional<Constraint> constraint_from_string(const std::string& name);

// One insertion: the part, the approach it comes along and the grasp that holds it.
struct PlanStep {
  std::string part;
  Approach approach = Approach::top;
  int grasp = 0;         // index into the part's grasps (see grasp_description)
  std::string grasp_description;
  // The general cell: the unit direction the part comes from (world; it moves by −from into
  // place), and the parts arms hold once it is placed.
  Eigen::Vector3d from = Eigen::Vector3d::Zero();
  std::vector<std::string> held;
};

// How a step's part goes in, for people: "top", "+axial", … (the paper cell), "from +z" or
// "from (0.71, 0.00, 0.71)" (the general cell's direction), "fixture".
std::string approach_text(const PlanStep& step);

// Why a part could not be added to a partial assembly.
struct BlockedPart {
  std::string part;
  Constraint constraint = Constraint::not_connected;
  std::vector<std::string> parts;  // the parts involved (blockers, or the parts left unfastened)
};

// What the planner's pairwise tables say with every other part placed — counts a heuristic could
// compute without searching any order (the difficulty report checks that none predicts the
// labels).
struct BlockingCounts {
  int approaches = 0;                 // (part, approach) pairs
  int blocked_approaches = 0;         // … along which the part hits another part
  int grasps = 0;                     // (part, approach, grasp) triples on clear approaches
  int blocked_grasps = 0;             // … whose fingers hit another part or the table
  int parts_that_cannot_go_last = 0;  // parts with no clear way in once all others are placed
};

// How much of a plan to make: everything, or the verdict and blocking counts only (no sequences,
// partial sequences or reasons), for a caller that labels many candidates and keeps few.
enum class PlanDetail { full, verdict };

struct PlanResult {
  PlanStatus status = PlanStatus::unknown;
  std::vector<std::vector<std::string>> sequences;  // every feasible sequence (up to max_sequences)
  std::vector<std::vector<PlanStep>> steps;         // per sequence, how each part goes in
  bool sequences_truncated = false;
  // Infeasible (or unknown): the deepest partial sequences reached, and for each the reason every
  // remaining part could not be added. When no part can even go first, one empty partial sequence
  // with every part's reason.
  std::vector<std::vector<std::string>> deepest_partial;
  std::vector<std::vector<BlockedPart>> reasons;
  long states_visited = 0;
  BlockingCounts blocking;  // the tables' counts with every other part placed
};

class AssemblyPlanner {
 public:
  explicit AssemblyPlanner(RobotConfig robot);
  ~AssemblyPlanner();
  AssemblyPlanner(const AssemblyPlanner&) = delete;
  AssemblyPlanner& operator=(const AssemblyPlanner&) = delete;

  // Plans the assembly. Collision geometry of each mesh is cached across calls (one planner per
  // thread).
  PlanResult plan(const geometry::AssemblyGeometry& geometry, PlanDetail detail = PlanDetail::full);

  // Re-checks a sequence step by step against the geometry of the parts placed before each step
  // (not the pairwise tables of plan()): connectivity, the recorded approach and grasp free of
  // collisions, the holding limit. Returns what is wrong, or nothing when the sequence is valid.
  std::optional<std::string> check_sequence(const geometry::AssemblyGeometry& geometry,
                                            const std::vector<PlanStep>& steps);

  // The blocking tables of plan(), counted with every other part placed.
  BlockingCounts blocking_counts(const geometry::AssemblyGeometry& geometry);

  const RobotConfig& robot() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// {"status", "feasible" (null when unknown), "sequences", "steps", "reasons": {"deepest_partial",
//  "blocked": [[{"part", "constraint", "parts"}]]}, "states_visited", "sequences_truncated"}; a
// general-cell step also has "from" ([x, y, z]) and "held" (part ids).
nlohmann::json plan_to_json(const PlanResult& result);

}  // namespace feasiflow::graph
