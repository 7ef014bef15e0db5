#include "samples/generator/part_moves.h"

namespace feasiflow::samples {

std::vector<std::pair<int, Eigen::Vector2d>> single_part_moves(int n_parts, const std::vector<double>& moves_mm) {
  std::vector<std::pair<int, Eigen::Vector2d>> moves;
  for (int p = 0; p < n_parts; ++p) {
    for (double step : moves_mm) {
      for (const Eigen::Vector2d& direction : {Eigen::Vector2d(1, 0), Eigen::Vector2d(-1, 0), Eigen::Vector2d(0, 1), Eigen::Vector2d(0, -1)}) {
        moves.emplace_back(p, step * direction);
      }
    }
  }
  return moves;
}

}  // namespace feasiflow::samples
