#include "geometry/surface_contacts.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

namespace feasiflow::geometry {

namespace {

using Polygon2 = std::vector<Eigen::Vector2d>;

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

double signed_area(const Polygon2& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) twice += cross2(polygon[i], polygon[(i + 1) % polygon.size()]);
  return 0.5 * twice;
}

// Sutherland–Hodgman: subject clipped by a counter-clockwise convex polygon.
Polygon2 clip_convex(Polygon2 subject, const Polygon2& clip) {
  for (std::size_t e = 0; e < clip.size() && !subject.empty(); ++e) {
    const Eigen::Vector2d p = clip[e], q = clip[(e + 1) % clip.size()];
    auto inside = [&](const Eigen::Vector2d& x) { return cross2(q - p, x - p) >= 0.0; };
    Polygon2 output;
    for (std::size_t i = 0; i < subject.size(); ++i) {
      const Eigen::Vector2d cur = subject[i], prev = subject[(i + subject.size() - 1) % subject.size()];
      const bool cur_in = inside(cur), prev_in = inside(prev);
      if (cur_in != prev_in) {
        const double t = cross2(q - p, p - prev) / cross2(q - p, cur - prev);
        output.push_back(prev + t * (cur - prev));
      }
      if (cur_in) output.push_back(cur);
    }
    subject = std::move(output);
  }
  return subject;
}

struct Triangle2 {
  Polygon2 corners;  // counter-clockwise
  Eigen::Vector2d lo, hi;
};

std::vector<Triangle2> project(const Surface& s, const Eigen::Vector3d& origin,
                               const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  std::vector<Triangle2> out;
  for (Eigen::Index t = 0; t < s.triangles_mm.rows() / 3; ++t) {
    Triangle2 tri;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d d = s.triangles_mm.row(3 * t + k).transpose() - origin;
      tri.corners.emplace_back(d.dot(u), d.dot(v));
    }
    if (signed_area(tri.corners) < 0) std::swap(tri.corners[1], tri.corners[2]);
    if (std::abs(signed_area(tri.corners)) < 1e-12) continue;
    tri.lo = tri.corners[0].cwiseMin(tri.corners[1]).cwiseMin(tri.corners[2]);
    tri.hi = tri.corners[0].cwiseMax(tri.corners[1]).cwiseMax(tri.corners[2]);
    out.push_back(std::move(tri));
  }
  return out;
}

// Buckets triangles into a uniform grid of about one triangle per cell, so that the candidates
// overlapping a query box are found without scanning every triangle (meshes of 100k triangles).
class TriangleGrid {
 public:
  explicit TriangleGrid(const std::vector<Triangle2>& triangles) : stamp_(triangles.size(), 0) {
    if (triangles.empty()) return;
    lo_ = triangles[0].lo;
    Eigen::Vector2d hi = triangles[0].hi;
    for (const Triangle2& t : triangles) {
      lo_ = lo_.cwiseMin(t.lo);
      hi = hi.cwiseMax(t.hi);
    }
    const Eigen::Vector2d size = (hi - lo_).cwiseMax(1e-9);
    cell_ = std::max(std::sqrt(size.prod() / static_cast<double>(triangles.size())), 1e-9);
    cols_ = std::clamp(static_cast<int>(size.x() / cell_) + 1, 1, 2048);
    rows_ = std::clamp(static_cast<int>(size.y() / cell_) + 1, 1, 2048);
    cell_ = std::max(size.x() / (cols_ - 0.5), size.y() / (rows_ - 0.5));
    cells_.resize(static_cast<std::size_t>(cols_) * rows_);
    for (std::size_t i = 0; i < triangles.size(); ++i) {
      visit(triangles[i].lo, triangles[i].hi, [&](std::vector<int>& cell) { cell.push_back(static_cast<int>(i)); });
    }
  }

  // Calls found(index) once for each triangle whose cell range meets the box [lo, hi].
  template <typename Found>
  void candidates(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, Found found) {
    ++query_;
    visit(lo, hi, [&](std::vector<int>& cell) {
      for (int i : cell) {
        if (stamp_[i] == query_) continue;
        stamp_[i] = query_;
        found(i);
      }
    });
  }

 private:
  template <typename Visit>
  void visit(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, Visit visit_cell) {
    if (cells_.empty()) return;
    auto column = [&](double x) { return std::clamp(static_cast<int>((x - lo_.x()) / cell_), 0, cols_ - 1); };
    auto row = [&](double y) { return std::clamp(static_cast<int>((y - lo_.y()) / cell_), 0, rows_ - 1); };
    for (int c = column(lo.x()); c <= column(hi.x()); ++c) {
      for (int r = row(lo.y()); r <= row(hi.y()); ++r) visit_cell(cells_[static_cast<std::size_t>(r) * cols_ + c]);
    }
  }

  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero();
  double cell_ = 1.0;
  int cols_ = 0, rows_ = 0;
  std::vector<std::vector<int>> cells_;
  std::vector<unsigned> stamp_;
  unsigned query_ = 0;
};


// The facets of a surface with a closest-point tree over them, for contacts with a curved patch.
// Plain double arithmetic: distances to within a tolerance, no exact predicates needed.
using FacetKernel = CGAL::Simple_cartesian<double>;
using FacetTriangles = std::vector<FacetKernel::Triangle_3>;
using FacetPrimitive = CGAL::AABB_triangle_primitive<FacetKernel, FacetTriangles::const_iterator>;
using FacetTree = CGAL::AABB_tree<CGAL::AABB_traits<FacetKernel, FacetPrimitive>>;

struct Facets {
  FacetTriangles triangles;
  std::vector<Eigen::Vector3d> centroid, unit_normal;
  std::vector<double> area_mm2;
  FacetTree tree;

  explicit Facets(const Surface& s) {
    for (Eigen::Index t = 0; t < s.triangles_mm.rows() / 3; ++t) {
      const Eigen::Vector3d a = s.triangles_mm.row(3 * t), b = s.triangles_mm.row(3 * t + 1), c = s.triangles_mm.row(3 * t + 2);
      const Eigen::Vector3d n = (b - a).cross(c - a);
      if (!(n.norm() > 0.0)) continue;
      auto point = [](const Eigen::Vector3d& p) { return FacetKernel::Point_3(p.x(), p.y(), p.z()); };
      triangles.emplace_back(point(a), point(b), point(c));
      centroid.push_back((a + b + c) / 3.0);
      unit_normal.push_back(n.normalized());
      area_mm2.push_back(0.5 * n.norm());
    }
    tree.insert(triangles.begin(), triangles.end());
    tree.accelerate_distance_queries();
  }
};

struct TouchingFacets {
  double area_mm2 = 0.0;
  double gap_mm = 0.0;  // area-weighted mean signed distance
};

struct Box {
  Eigen::Vector3d lo, hi;
};

Box bounding_box(const Surface& s) {
  return {s.triangles_mm.colwise().minCoeff().transpose(), s.triangles_mm.colwise().maxCoeff().transpose()};
}

double box_gap(const Box& a, const Box& b) { return (b.lo - a.hi).cwiseMax(a.lo - b.hi).maxCoeff(); }

// For the curved surface `from`: the facets that touch each of the candidate surfaces — the
// closest point of the candidate within max_gap_mm of the facet's centroid, on a facet that faces
// it within max_curved_angle_deg — each facet counted once, for the nearest candidate it touches
// (so a dowel's facet between two sectors of a bore is not counted twice).
std::map<std::size_t, TouchingFacets> touching_facets(const Facets& from, const std::vector<std::pair<std::size_t, const Facets*>>& candidates,
                                                      const ContactOptions& options) {
  const double cos_tolerance = std::cos(options.max_curved_angle_deg * M_PI / 180.0);
  std::map<std::size_t, TouchingFacets> out;
  for (std::size_t f = 0; f < from.centroid.size(); ++f) {
    const Eigen::Vector3d& c = from.centroid[f];
    const FacetKernel::Point_3 query(c.x(), c.y(), c.z());
    double best_distance = options.max_gap_mm, best_gap = 0.0;
    std::size_t best = candidates.size();
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      const Facets& to = *candidates[k].second;
      if (to.triangles.empty()) continue;
      const auto [closest, primitive] = to.tree.closest_point_and_primitive(query);
      const Eigen::Vector3d q(closest.x(), closest.y(), closest.z());
      const double distance = (q - c).norm();
      if (distance > best_distance) continue;
      const auto j = static_cast<std::size_t>(primitive - to.triangles.begin());
      if (from.unit_normal[f].dot(to.unit_normal[j]) > -cos_tolerance) continue;
      best_distance = distance;
      best_gap = (q - c).dot(from.unit_normal[f]);
      best = k;
    }
    if (best == candidates.size()) continue;
    TouchingFacets& t = out[candidates[best].first];
    t.area_mm2 += from.area_mm2[f];
    t.gap_mm += from.area_mm2[f] * best_gap;
  }
  for (auto& [surface, t] : out) t.gap_mm /= t.area_mm2;
  return out;
}

}  // namespace

double projected_overlap_area(const Surface& a, const Surface& b) {
  const std::vector<Triangle2> ta = project(a, a.centroid_mm, a.axis_u, a.axis_v);
  const std::vector<Triangle2> tb = project(b, a.centroid_mm, a.axis_u, a.axis_v);
  TriangleGrid grid(tb);
  double area = 0.0;
  for (const Triangle2& x : ta) {
    grid.candidates(x.lo, x.hi, [&](int j) {
      const Triangle2& y = tb[j];
      if ((x.hi.array() < y.lo.array()).any() || (y.hi.array() < x.lo.array()).any()) return;
      const Polygon2 overlap = clip_convex(x.corners, y.corners);
      if (overlap.size() >= 3) area += std::abs(signed_area(overlap));
    });
  }
  return area;
}

std::vector<SurfaceContact> find_surface_contacts(const std::vector<Surface>& surfaces,
                                                  const std::vector<int>& part_of_surface,
                                                  const ContactOptions& options) {
  const double cos_tolerance = std::cos(options.max_angle_deg * M_PI / 180.0);
  std::vector<Box> boxes;
  for (const Surface& s : surfaces) boxes.push_back(bounding_box(s));
  std::vector<std::unique_ptr<Facets>> facets(surfaces.size());
  auto facets_of = [&](std::size_t i) -> const Facets* {
    if (!facets[i]) facets[i] = std::make_unique<Facets>(surfaces[i]);
    return facets[i].get();
  };
  std::vector<std::map<std::size_t, TouchingFacets>> touching(surfaces.size());
  for (std::size_t a = 0; a < surfaces.size(); ++a) {
    if (!surfaces[a].curved) continue;
    std::vector<std::pair<std::size_t, const Facets*>> candidates;
    for (std::size_t b = 0; b < surfaces.size(); ++b) {
      if (part_of_surface[a] != part_of_surface[b] && box_gap(boxes[a], boxes[b]) <= options.max_gap_mm) candidates.emplace_back(b, facets_of(b));
    }
    if (!candidates.empty()) touching[a] = touching_facets(*facets_of(a), candidates, options);
  }
  auto touching_area = [&](std::size_t from, std::size_t to) {
    const auto it = touching[from].find(to);
    return it == touching[from].end() ? TouchingFacets{} : it->second;
  };
  std::vector<SurfaceContact> contacts;
  for (std::size_t a = 0; a < surfaces.size(); ++a) {
    for (std::size_t b = a + 1; b < surfaces.size(); ++b) {
      if (part_of_surface[a] == part_of_surface[b]) continue;
      const Surface& sa = surfaces[a];
      const Surface& sb = surfaces[b];
      if (sa.curved || sb.curved) {
        const TouchingFacets from_a = touching_area(a, b), from_b = touching_area(b, a);
        // Both curved: the smaller side (the coarser tessellation's facets may miss).
        const bool use_a = sa.curved && (!sb.curved || from_a.area_mm2 <= from_b.area_mm2);
        const TouchingFacets& t = use_a ? from_a : from_b;
        if (t.area_mm2 < options.min_area_mm2) continue;
        contacts.push_back({static_cast<int>(a), static_cast<int>(b), t.gap_mm, t.area_mm2});
        continue;
      }
      if (sa.normal.dot(sb.normal) > -cos_tolerance) continue;
      const double gap = sa.normal.dot(sb.centroid_mm) - sa.offset_mm;
      if (std::abs(gap) > options.max_gap_mm) continue;
      const double area = projected_overlap_area(sa, sb);
      if (area < options.min_area_mm2) continue;
      contacts.push_back({static_cast<int>(a), static_cast<int>(b), gap, area});
    }
  }
  return contacts;
}

}  // namespace feasiflow::geometry
