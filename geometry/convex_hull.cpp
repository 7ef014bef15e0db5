#include "geometry/convex_hull.h"

#include <algorithm>

namespace feasiflow::geometry {

std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const auto& p, const auto& q) { return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y()); });
  const std::size_t n = points.size();
  if (n < 3) return points;
  std::vector<Eigen::Vector2d> hull(2 * n);
  std::size_t k = 0;
  auto turn = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d a = hull[k - 1] - hull[k - 2], b = p - hull[k - 2];
    return a.x() * b.y() - a.y() * b.x();
  };
  for (std::size_t i = 0; i < n; ++i) {
    while (k >= 2 && turn(points[i]) <= 1e-12) --k;
    hull[k++] = points[i];
  }
  for (std::size_t i = n - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && turn(points[i]) <= 1e-12) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

}  // namespace feasiflow::geometry
