// static_equilibrium: can a set of rigid bodies resting on each other stand still under gravity?
// The rigid-block equilibrium test of masonry and assembly stability analysis: a linear program
// over contact forces at the corners of each contact region (any pressure over a convex region is a
// combination of forces at its corners), each force inside a Coulomb friction cone (linearised as
// a pyramid), every free body's forces and torques balancing its weight. Bodies held still (the
// table, fixtures, parts an arm holds) need no balance. Fastened joints (a bolted bracket) take any
// force and torque. The LP minimises the total imbalance (L1), so when no equilibrium exists the
// bodies left out of balance are the ones that would move.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace feasiflow::graph {

struct RigidBody {
  double mass = 1.0;                    // any unit: only ratios between bodies matter (> 0)
  Eigen::Vector3d centre_of_mass_mm;
  bool fixed = false;                   // held still: no balance required
};

// A point of contact: body `from` pushes body `to` along `normal` (unit) at `point_mm`, with
// friction in the plane normal to it.
struct ContactForcePoint {
  int from = -1, to = -1;
  Eigen::Vector3d point_mm;
  Eigen::Vector3d normal;
  // A clearance fit: the faces bear against each other but nothing presses them together, so no
  // friction (else the LP could squeeze a loose peg to hold it up).
  bool frictionless = false;
};

// A fastened joint between two bodies: any force and torque at point_mm.
struct FastenedJoint {
  int a = -1, b = -1;
  Eigen::Vector3d point_mm;
};

struct EquilibriumResult {
  bool stands = false;
  std::vector<int> moving;   // free bodies left out of balance (empty when it stands), ascending
  double imbalance = 0.0;    // the LP's optimum, relative to the free bodies' total weight
};

struct EquilibriumOptions {
  double friction = 0.5;          // Coulomb coefficient
  int pyramid_edges = 8;          // edges of the linearised friction cone (≥ 3)
  double tolerance = 1e-6;        // relative imbalance still counted as balanced
};

// Inputs: bodies; contact points and fastened joints between them (indices into bodies); one or
// more directions of gravity, unit vectors (e.g. (0, 0, −1), then tilted ones: only the right-hand
// side changes, so each after the first starts from the last one's basis). Output: whether an
// equilibrium exists under every one, and if not, for the first that has none, which free bodies
// stay out of balance. Throws std::runtime_error when the LP solver fails.
EquilibriumResult static_equilibrium(const std::vector<RigidBody>& bodies, const std::vector<ContactForcePoint>& contacts,
                                     const std::vector<FastenedJoint>& joints, const std::vector<Eigen::Vector3d>& gravities,
                                     const EquilibriumOptions& options = {});

}  // namespace feasiflow::graph
