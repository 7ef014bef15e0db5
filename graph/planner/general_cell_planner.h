// GeneralCellPlanner: AssemblyPlanner's search for the general cell (RobotConfig::cell == general).
// A state is the set of placed parts and the parts arms hold (each with the grasp it was placed
// with). Fixtures are placed first by the cell. A part can follow when
//  - it rests on something: it touches the table or a placed part (within the clearance);
//  - some straight path from far away to its pose (insertion_directions) is free of the table and
//    the placed parts, and some grasp of it (grasp_candidates) keeps the gripper's bodies free of
//    them and of the holding grippers along the same path (touching and sliding allowed);
//  - the placed parts then stand (static_equilibrium, gravity tilted by the margin included), with
//    the arms holding at most arms − 1 of them: parts already held, or the one just placed;
// and the finished assembly stands with no arm holding anything. The straight-path tables (part p
// along direction d hits q; the gripper of grasp k hits q) are filled as the search asks for them.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/assembly_geometry.h"
#include "graph/planner/assembly_planner.h"
#include "graph/planner/robot_config.h"

namespace feasiflow::graph {

class GeneralCellPlanner {
 public:
  explicit GeneralCellPlanner(RobotConfig robot);  // robot.cell must be general
  ~GeneralCellPlanner();
  GeneralCellPlanner(const GeneralCellPlanner&) = delete;
  GeneralCellPlanner& operator=(const GeneralCellPlanner&) = delete;

  // As AssemblyPlanner::plan. Collision models and grasps of each mesh are kept across calls.
  PlanResult plan(const geometry::AssemblyGeometry& geometry, PlanDetail detail);
  // As AssemblyPlanner::check_sequence: every rule above step by step, on straight-path checks made
  // anew for the recorded direction, grasp and held parts (the search's tables unused).
  std::optional<std::string> check_sequence(const geometry::AssemblyGeometry& geometry, const std::vector<PlanStep>& steps);
  // Counts over the six axis directions with every other part placed, blocking as seen at the
  // contacts (a step along the direction, the gripper at the pose; grasps up to the first clear).
  BlockingCounts blocking_counts(const geometry::AssemblyGeometry& geometry);

  struct Impl;  // the cell and the collision models of the meshes seen (general_cell_planner.cpp)

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace feasiflow::graph
