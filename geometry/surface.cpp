#include "geometry/surface.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace feasiflow::geometry {

namespace {

// Convex hull of 2-D points (Andrew's monotone chain), counter-clockwise, no collinear points.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (points.size() < 3) return points;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (std::size_t i = points.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], points[i - 1]) <= 0) --k;
    hull[k++] = points[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

// Any unit vector orthogonal to n.
Eigen::Vector3d orthogonal_unit(const Eigen::Vector3d& n) {
  const Eigen::Vector3d helper =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return n.cross(helper).normalized();
}

// Makes the sign of an axis canonical: its largest-magnitude component is positive.
Eigen::Vector3d canonical_sign(const Eigen::Vector3d& axis) {
  Eigen::Index largest = 0;
  axis.cwiseAbs().maxCoeff(&largest);
  return axis[largest] < 0 ? Eigen::Vector3d(-axis) : axis;
}

// Appends the grid nodes of spacing_mm in the surface's rectangle frame that lie on its triangles.
void add_grid_points(const Surface& surface, double spacing_mm, std::vector<Eigen::Vector3d>& points) {
  // Grid nodes at integer multiples of spacing from the rectangle's corner, tested per triangle
  // within its own bounding box; a node on an edge shared by two triangles is kept once.
  const Eigen::Vector3d corner = surface.rectangle_center_mm - 0.5 * surface.extents_mm.x() * surface.axis_u -
                                 0.5 * surface.extents_mm.y() * surface.axis_v;
  auto to_2d = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = p - corner;
    return Eigen::Vector2d(d.dot(surface.axis_u) / spacing_mm, d.dot(surface.axis_v) / spacing_mm);
  };
  std::vector<std::pair<long, long>> taken;
  for (Eigen::Index t = 0; t < surface.triangles_mm.rows() / 3; ++t) {
    const Eigen::Vector2d a = to_2d(surface.triangles_mm.row(3 * t).transpose());
    const Eigen::Vector2d b = to_2d(surface.triangles_mm.row(3 * t + 1).transpose());
    const Eigen::Vector2d c = to_2d(surface.triangles_mm.row(3 * t + 2).transpose());
    const double twice_area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    if (std::abs(twice_area) < 1e-12) continue;
    const Eigen::Vector2d lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
    for (long i = static_cast<long>(std::ceil(lo.x())); i <= static_cast<long>(std::floor(hi.x())); ++i) {
      for (long j = static_cast<long>(std::ceil(lo.y())); j <= static_cast<long>(std::floor(hi.y())); ++j) {
        const Eigen::Vector2d p(static_cast<double>(i), static_cast<double>(j));
        auto edge = [&](const Eigen::Vector2d& o, const Eigen::Vector2d& q) {
          return ((q - o).x() * (p - o).y() - (q - o).y() * (p - o).x()) / twice_area;
        };
        if (edge(a, b) >= 0 && edge(b, c) >= 0 && edge(c, a) >= 0) taken.emplace_back(i, j);
      }
    }
  }
  std::sort(taken.begin(), taken.end());
  taken.erase(std::unique(taken.begin(), taken.end()), taken.end());
  for (const auto& [i, j] : taken) {
    points.push_back(corner + spacing_mm * (static_cast<double>(i) * surface.axis_u +
                                            static_cast<double>(j) * surface.axis_v));
  }
}

}  // namespace

Surface surface_from_triangles(const Eigen::MatrixX3d& triangles_mm, const Eigen::Vector3d& normal) {
  Surface s;
  s.normal = normal.normalized();
  s.triangles_mm = triangles_mm;
  const Eigen::Index n_triangles = triangles_mm.rows() / 3;
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  for (Eigen::Index t = 0; t < n_triangles; ++t) {
    const Eigen::Vector3d a = triangles_mm.row(3 * t), b = triangles_mm.row(3 * t + 1),
                          c = triangles_mm.row(3 * t + 2);
    const double area = 0.5 * (b - a).cross(c - a).norm();
    s.area_mm2 += area;
    weighted += area * (a + b + c) / 3.0;
  }
  s.centroid_mm = s.area_mm2 > 0 ? Eigen::Vector3d(weighted / s.area_mm2)
                                 : Eigen::Vector3d(triangles_mm.colwise().mean().transpose());
  s.offset_mm = s.normal.dot(s.centroid_mm);

  // Minimum-area bounding rectangle: one side lies on a hull edge (rotating calipers).
  const Eigen::Vector3d e1 = orthogonal_unit(s.normal);
  const Eigen::Vector3d e2 = s.normal.cross(e1);
  std::vector<Eigen::Vector2d> projected;
  projected.reserve(triangles_mm.rows());
  for (Eigen::Index r = 0; r < triangles_mm.rows(); ++r) {
    const Eigen::Vector3d p = triangles_mm.row(r).transpose() - s.centroid_mm;
    projected.emplace_back(p.dot(e1), p.dot(e2));
  }
  const std::vector<Eigen::Vector2d> hull = convex_hull(projected);
  double best_area = std::numeric_limits<double>::infinity();
  Eigen::Vector2d best_dir(1, 0), best_min(0, 0), best_max(0, 0);
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d edge = hull[(i + 1) % hull.size()] - hull[i];
    if (edge.norm() < 1e-12) continue;
    const Eigen::Vector2d dir = edge.normalized();
    const Eigen::Vector2d perp(-dir.y(), dir.x());
    Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
    for (const Eigen::Vector2d& p : hull) {
      const Eigen::Vector2d q(p.dot(dir), p.dot(perp));
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    const double area = (hi - lo).prod();
    if (area < best_area - 1e-9) {
      best_area = area;
      best_dir = dir;
      best_min = lo;
      best_max = hi;
    }
  }
  Eigen::Vector3d u = best_dir.x() * e1 + best_dir.y() * e2;
  Eigen::Vector3d v = s.normal.cross(u);
  Eigen::Vector2d extent = best_max - best_min;
  Eigen::Vector2d mid = 0.5 * (best_min + best_max);
  if (extent.y() > extent.x()) {
    std::swap(extent.x(), extent.y());
    std::swap(mid.x(), mid.y());
    std::swap(u, v);
  }
  s.rectangle_center_mm = s.centroid_mm + mid.x() * u + mid.y() * v;
  s.axis_u = canonical_sign(u);
  s.axis_v = s.normal.cross(s.axis_u);
  s.extents_mm = extent;
  return s;
}

Surface transformed(const Surface& surface, const Eigen::Isometry3d& pose) {
  Surface s = surface;
  const Eigen::Matrix3d r = pose.linear();
  s.normal = r * surface.normal;
  s.centroid_mm = pose * surface.centroid_mm;
  s.rectangle_center_mm = pose * surface.rectangle_center_mm;
  s.axis_u = r * surface.axis_u;
  s.axis_v = r * surface.axis_v;
  s.offset_mm = s.normal.dot(s.centroid_mm);
  s.triangles_mm = (surface.triangles_mm * r.transpose()).rowwise() + pose.translation().transpose();
  return s;
}

Eigen::MatrixX3d sample_surface(const Surface& surface, double spacing_mm) {
  std::vector<Eigen::Vector3d> points;
  for (Eigen::Index r = 0; r < surface.triangles_mm.rows(); ++r) {
    points.push_back(surface.triangles_mm.row(r).transpose());
  }
  std::sort(points.begin(), points.end(), [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (surface.curved) {
    for (Eigen::Index t = 0; t < surface.triangles_mm.rows() / 3; ++t) {
      points.push_back(surface.triangles_mm.middleRows(3 * t, 3).colwise().mean().transpose());
    }
    // A finely tessellated patch keeps about four points per spacing² of its area (at least 8).
    const double wanted = std::max(8.0, 4.0 * surface.area_mm2 / (spacing_mm * spacing_mm));
    const auto stride = static_cast<std::size_t>(std::ceil(static_cast<double>(points.size()) / wanted));
    if (stride > 1) {
      std::size_t kept = 0;
      for (std::size_t k = 0; k < points.size(); k += stride) points[kept++] = points[k];
      points.resize(kept);
    }
  } else {
    add_grid_points(surface, spacing_mm, points);
  }
  Eigen::MatrixX3d out(points.size(), 3);
  for (std::size_t k = 0; k < points.size(); ++k) out.row(k) = points[k].transpose();
  return out;
}

}  // namespace feasiflow::geometry
