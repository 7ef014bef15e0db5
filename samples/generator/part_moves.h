// The one-part moves that turn a design into a near-miss of itself: part p translated in the
// table plane by each distance of moves_mm along +x, −x, +y and −y. The matched-pair generator
// draws a pair's second design from them; samples::perturbed_designs draws a background of
// near-misses from them.
#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

namespace feasiflow::samples {

// (part, translation in mm) for every part of a design of n_parts, every distance of moves_mm
// and every direction, in that nesting order: n_parts · moves_mm.size() · 4 moves.
std::vector<std::pair<int, Eigen::Vector2d>> single_part_moves(int n_parts, const std::vector<double>& moves_mm);

}  // namespace feasiflow::samples
