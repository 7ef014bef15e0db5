#include "graph/planner/grasp_candidates.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "geometry/surface_contacts.h"

namespace feasiflow::graph {

namespace {

using geometry::Surface;
using geometry::TriangleMesh;

// A box [lo, hi] given in a grasp frame (columns x, y, z of `frame`, origin `centre`), in the part
// frame.
TriangleMesh box_in_frame(const Eigen::Matrix3d& frame, const Eigen::Vector3d& centre, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = frame;
  pose.translation() = centre;
  return geometry::transformed(geometry::box_mesh(lo, hi), pose);
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Is p inside the convex polygon (either orientation)?
bool inside_convex(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  bool positive = false, negative = false;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const double side = cross2(polygon[(i + 1) % polygon.size()] - polygon[i], p - polygon[i]);
    positive = positive || side > 1e-9;
    negative = negative || side < -1e-9;
  }
  return !(positive && negative);
}

// A region of a plane as convex 2D pieces in an (origin, u, v) frame.
struct PlanarRegion {
  Eigen::Vector3d origin, u, v;
  std::vector<std::vector<Eigen::Vector2d>> pieces;
  Eigen::Vector2d to_2d(const Eigen::Vector3d& p) const { return {(p - origin).dot(u), (p - origin).dot(v)}; }
  Eigen::Vector3d to_3d(const Eigen::Vector2d& q) const { return origin + q.x() * u + q.y() * v; }
  bool contains(const Eigen::Vector2d& q) const {
    return std::any_of(pieces.begin(), pieces.end(), [&](const auto& piece) { return inside_convex(piece, q); });
  }
};

PlanarRegion region_of_pieces(const Surface& plane, const std::vector<std::vector<Eigen::Vector3d>>& pieces) {
  PlanarRegion r{plane.centroid_mm, plane.axis_u, plane.axis_v, {}};
  for (const auto& piece : pieces) {
    std::vector<Eigen::Vector2d> corners;
    for (const Eigen::Vector3d& c : piece) corners.push_back(r.to_2d(c));
    r.pieces.push_back(std::move(corners));
  }
  return r;
}

PlanarRegion region_of_surface(const Surface& s) {
  std::vector<std::vector<Eigen::Vector3d>> triangles;
  for (Eigen::Index t = 0; t < s.triangles_mm.rows() / 3; ++t) {
    triangles.push_back({s.triangles_mm.row(3 * t).transpose(), s.triangles_mm.row(3 * t + 1).transpose(), s.triangles_mm.row(3 * t + 2).transpose()});
  }
  return region_of_pieces(s, triangles);
}

// Grid points of the region at spacing_mm (and the largest piece's centroid when none falls
// inside), at most `count`, spread as below; `keep` filters them.
template <typename Keep>
std::vector<Eigen::Vector2d> points_in(const PlanarRegion& region, double spacing_mm, const Eigen::Vector3d& near, int count, Keep keep) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = Eigen::Vector2d::Constant(-1e300);
  double largest = -1.0;
  Eigen::Vector2d largest_centroid = Eigen::Vector2d::Zero();
  for (const auto& piece : region.pieces) {
    double twice_area = 0.0;
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < piece.size(); ++i) {
      lo = lo.cwiseMin(piece[i]);
      hi = hi.cwiseMax(piece[i]);
      centroid += piece[i];
      twice_area += cross2(piece[i], piece[(i + 1) % piece.size()]);
    }
    if (std::abs(twice_area) > largest && !piece.empty()) {
      largest = std::abs(twice_area);
      largest_centroid = centroid / static_cast<double>(piece.size());
    }
  }
  std::vector<Eigen::Vector2d> points;
  if (region.pieces.empty()) return points;
  // At most about 4096 grid points: a coarser grid on large faces.
  const Eigen::Vector2d size = hi - lo;
  const double step = std::max(spacing_mm, std::sqrt(std::max(size.prod(), 0.0) / 4096.0));
  const Eigen::Vector2d centre = (lo + hi) / 2.0;
  const int nx = static_cast<int>(size.x() / (2 * step)), ny = static_cast<int>(size.y() / (2 * step));
  for (int i = -nx; i <= nx; ++i) {
    for (int j = -ny; j <= ny; ++j) {
      const Eigen::Vector2d q = centre + step * Eigen::Vector2d(i, j);
      if (region.contains(q) && keep(q)) points.push_back(q);
    }
  }
  if (points.empty() && keep(largest_centroid)) points.push_back(largest_centroid);
  // The point nearest `near`, then each time the one farthest from those taken: a grasp at the centre
  // of mass and others spread to the region's ends (where the palm may clear a wide part).
  const Eigen::Vector2d target = region.to_2d(near);
  std::vector<Eigen::Vector2d> taken;
  std::vector<double> distance(points.size(), 1e300);
  std::size_t next = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if ((points[i] - target).squaredNorm() < (points[next] - target).squaredNorm()) next = i;
  }
  while (!points.empty() && static_cast<int>(taken.size()) < count && static_cast<int>(taken.size()) < static_cast<int>(points.size())) {
    taken.push_back(points[next]);
    for (std::size_t i = 0; i < points.size(); ++i) {
      distance[i] = std::min(distance[i], (points[i] - taken.back()).squaredNorm());
      if (distance[i] > distance[next]) next = i;
    }
    if (distance[next] <= 0.0) break;
  }
  return taken;
}

// The jaw's bodies at a grasp: pinch axis x (unit), approach z (unit, ⟂ x), centre c midway
// between faces width apart.
GraspCandidate jaw_grasp(const Eigen::Vector3d& x, const Eigen::Vector3d& z, const Eigen::Vector3d& c, double width, const ParallelGripperConfig& g) {
  Eigen::Matrix3d frame;
  frame.col(0) = x;
  frame.col(2) = z;
  frame.col(1) = z.cross(x);
  GraspCandidate grasp;
  grasp.centre_mm = c;
  grasp.approach = z;
  grasp.width_mm = width;
  const double tip = g.pad_height_mm / 2.0, back = tip - g.finger_length_mm, half_pad = g.pad_width_mm / 2.0;
  grasp.bodies.push_back(box_in_frame(frame, c, {width / 2.0, -half_pad, back}, {width / 2.0 + g.finger_thickness_mm, half_pad, tip}));
  grasp.bodies.push_back(box_in_frame(frame, c, {-width / 2.0 - g.finger_thickness_mm, -half_pad, back}, {-width / 2.0, half_pad, tip}));
  const double half_palm = g.stroke_max_mm / 2.0 + g.finger_thickness_mm;
  grasp.bodies.push_back(box_in_frame(frame, c, {-half_palm, -g.palm_depth_mm / 2.0, back - g.palm_height_mm}, {half_palm, g.palm_depth_mm / 2.0, back}));
  return grasp;
}

std::string vector_text(const Eigen::Vector3d& v) { return fmt::format("({:.1f}, {:.1f}, {:.1f})", v.x(), v.y(), v.z()); }

// Approach axes about the pinch axis x: roll_steps of them, the first along `first` (⟂ x).
std::vector<Eigen::Vector3d> approach_axes(const Eigen::Vector3d& x, const Eigen::Vector3d& first, int steps) {
  const Eigen::Vector3d a = (first - first.dot(x) * x).normalized(), b = x.cross(a);
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < steps; ++k) {
    const double angle = 2.0 * M_PI * k / steps;
    out.push_back(std::cos(angle) * a + std::sin(angle) * b);
  }
  return out;
}

// The faces a pad can press on: the planar surfaces, and each curved patch split into groups of
// facets facing one way (within `angle_deg`), each group a surface of its own (the strip of a pin
// that one flat pad touches).
std::vector<Surface> grip_faces(const std::vector<Surface>& surfaces, double angle_deg) {
  const double cos_angle = std::cos(angle_deg * M_PI / 180.0);
  std::vector<Surface> faces;
  for (const Surface& s : surfaces) {
    if (!s.curved) {
      faces.push_back(s);
      continue;
    }
    std::vector<Eigen::Vector3d> normals;
    std::vector<std::vector<Eigen::Index>> groups;
    for (Eigen::Index t = 0; t < s.triangles_mm.rows() / 3; ++t) {
      const Eigen::Vector3d a = s.triangles_mm.row(3 * t), b = s.triangles_mm.row(3 * t + 1), c = s.triangles_mm.row(3 * t + 2);
      const Eigen::Vector3d n = (b - a).cross(c - a);
      if (!(n.norm() > 1e-12)) continue;
      std::size_t g = 0;
      while (g < normals.size() && normals[g].dot(n.normalized()) < cos_angle) ++g;
      if (g == normals.size()) normals.push_back(n.normalized()), groups.emplace_back();
      groups[g].push_back(t);
    }
    for (std::size_t g = 0; g < groups.size(); ++g) {
      Eigen::MatrixX3d triangles(3 * static_cast<Eigen::Index>(groups[g].size()), 3);
      for (std::size_t k = 0; k < groups[g].size(); ++k) triangles.middleRows(3 * static_cast<Eigen::Index>(k), 3) = s.triangles_mm.middleRows(3 * groups[g][k], 3);
      faces.push_back(geometry::surface_from_triangles(triangles, normals[g]));
    }
  }
  return faces;
}

// The pad's centre moved back along the approach axis z so that the fingertip does not pass the far
// end of the region it presses on (a bar lying on the table is held with the fingertips at its
// foot, not below it).
Eigen::Vector3d pad_centre(const PlanarRegion& region, const Eigen::Vector3d& point, const Eigen::Vector3d& z, double pad_height_mm) {
  double far_end = -1e300;
  for (const auto& piece : region.pieces) {
    for (const Eigen::Vector2d& c : piece) far_end = std::max(far_end, region.to_3d(c).dot(z));
  }
  const double tip = point.dot(z) + pad_height_mm / 2.0;
  return tip > far_end ? Eigen::Vector3d(point - (tip - far_end) * z) : point;
}

}  // namespace

std::vector<GraspCandidate> grasp_candidates(const std::vector<Surface>& surfaces, const Eigen::Vector3d& centre_of_mass_mm,
                                             const GeneralCellConfig& cell) {
  const ParallelGripperConfig& g = cell.gripper;
  const double cos_antipodal = std::cos(g.antipodal_angle_deg * M_PI / 180.0);
  std::vector<GraspCandidate> out;
  const std::vector<Surface> faces = grip_faces(surfaces, g.antipodal_angle_deg);
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const Surface& a = faces[i];
    for (std::size_t j = i + 1; j < faces.size(); ++j) {
      const Surface& b = faces[j];
      if (a.normal.dot(b.normal) > -cos_antipodal) continue;
      const double width = a.offset_mm + b.offset_mm * (-b.normal.dot(a.normal));
      if (width <= 0.0 || width < g.stroke_min_mm || width > g.stroke_max_mm) continue;
      const PlanarRegion overlap = region_of_pieces(a, geometry::projected_overlap_pieces(a, b));
      for (const Eigen::Vector2d& q : points_in(overlap, g.grasp_spacing_mm, centre_of_mass_mm, g.grasp_points, [](const auto&) { return true; })) {
        for (const Eigen::Vector3d& z : approach_axes(a.normal, a.axis_u, g.roll_steps)) {
          const Eigen::Vector3d on_a = pad_centre(overlap, overlap.to_3d(q), z, g.pad_height_mm);
          GraspCandidate grasp = jaw_grasp(a.normal, z, on_a - width / 2.0 * a.normal, width, g);
          grasp.description = fmt::format("parallel jaw across {:.1f} mm at {}, approaching along {}", width, vector_text(grasp.centre_mm), vector_text(z));
          out.push_back(std::move(grasp));
        }
      }
    }
  }
  // Suction on flat faces that hold the cup's disc.
  if (cell.suction.enabled) {
    const double r = cell.suction.cup_diameter_mm / 2.0;
    for (std::size_t i = 0; i < surfaces.size(); ++i) {
      const Surface& s = surfaces[i];
      if (s.curved || s.extents_mm.y() < 2.0 * r) continue;
      const PlanarRegion face = region_of_surface(s);
      const auto holds_disc = [&](const Eigen::Vector2d& q) {
        for (int k = 0; k < 8; ++k) {
          const double angle = M_PI * k / 4.0;
          if (!face.contains(q + r * Eigen::Vector2d(std::cos(angle), std::sin(angle)))) return false;
        }
        return true;
      };
      for (const Eigen::Vector2d& q : points_in(face, g.grasp_spacing_mm, centre_of_mass_mm, g.grasp_points, holds_disc)) {
        Eigen::Matrix3d frame;
        frame.col(0) = s.axis_u;
        frame.col(1) = s.axis_v;
        frame.col(2) = s.normal;
        GraspCandidate grasp;
        grasp.suction = true;
        grasp.centre_mm = face.to_3d(q);
        grasp.approach = -s.normal;
        grasp.bodies.push_back(box_in_frame(frame, grasp.centre_mm, {-r, -r, 0.0}, {r, r, cell.suction.tool_length_mm}));
        grasp.description = fmt::format("suction cup on face {} at {}, approaching along {}", i, vector_text(grasp.centre_mm), vector_text(grasp.approach));
        out.push_back(std::move(grasp));
      }
    }
  }
  return out;
}

}  // namespace feasiflow::graph
