// grasp_candidates: the ways the general cell's gripper can hold one part, from its surfaces.
// Parallel jaw: pairs of faces whose outward normals are anti-parallel and whose distance the
// stroke spans — planar faces, or opposite facets of a curved patch (a pin, a dowel) — with the
// pads centred on points where the two faces overlap (a part narrower than the pads is held as
// well), at several roll angles about the pinch axis. Suction: points of a flat face that holds
// the cup's disc. Each grasp comes with the gripper's bodies as closed meshes in the part frame
// (fingers and palm, or the cup and its tool), for collision checks against the part itself, the
// placed parts and the table.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "geometry/surface.h"
#include "geometry/triangle_mesh.h"
#include "graph/planner/robot_config.h"

namespace feasiflow::graph {

struct GraspCandidate {
  bool suction = false;
  Eigen::Vector3d centre_mm;                   // part frame: midway between the pads, or the cup's centre on the face
  Eigen::Vector3d approach;                    // part frame, unit: the direction the gripper moves to reach the part
  double width_mm = 0.0;                       // jaw opening at the grasp (0 for suction)
  std::vector<geometry::TriangleMesh> bodies;  // part frame (mm)
  std::string description;
};

// Inputs: surfaces of one part in its own frame (mm); its centre of mass (part frame, mm);
// the cell. Output: every candidate grasp, nearest the centre of mass first within each pair of
// faces, at most gripper.grasp_points points per pair and roll_steps approach axes per point.
std::vector<GraspCandidate> grasp_candidates(const std::vector<geometry::Surface>& surfaces, const Eigen::Vector3d& centre_of_mass_mm,
                                             const GeneralCellConfig& cell);

}  // namespace feasiflow::graph
