// insertion_directions: the straight ways a part may come in, as the directions it would leave its
// pose by (it comes from far along d and moves by −d into place). After the non-directional
// blocking graph (Wilson & Latombe): a part held by contacts with outward normals n_i may only
// leave along d with d·n_i ≤ 0 for all i, a polyhedral cone whose extreme rays lie among the −n_i,
// the cross products n_i × n_j and, where two walls face each other (a slot), the directions along
// the walls. The rays of the cone of each neighbour's contacts and of all of them, the six axes
// and points spread evenly over the sphere are the candidates a collision check then decides
// between: a peg's hole leaves its axis, a slot its length, whatever else is placed.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace feasiflow::graph {

// Inputs: the outward unit normals of the part's faces at its contacts, grouped by the part touched
// (any order, repeats allowed); how many sphere points to add. Output: unit directions, without two
// within 0.5° of each other, in this order: +z (from above), the other axes, the cones' rays, the
// sphere's points (a Fibonacci lattice).
std::vector<Eigen::Vector3d> insertion_directions(const std::vector<std::vector<Eigen::Vector3d>>& normals_by_neighbour, int sphere_points);

}  // namespace feasiflow::graph
