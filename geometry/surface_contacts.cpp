#include "geometry/surface_contacts.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <stdexcept>
#include <unordered_map>

#include "geometry/convex_hull.h"
#include "geometry/internal/bit_hash.h"
#include "geometry/internal/triangle_tree.h"

namespace feasiflow::geometry {

namespace {

// A polygon in fixed storage, as clipping runs for every pair of facing triangles: a triangle cut
// by the 3 half-planes of another keeps at most twice its corners per cut (each corner, plus one
// crossing per edge, even where rounding flips the inside test), so at most 3·2³.
struct Polygon2 {
  std::array<Eigen::Vector2d, 24> corner;
  std::size_t size = 0;
  void push_back(const Eigen::Vector2d& p) { corner[size++] = p; }
  const Eigen::Vector2d& operator[](std::size_t i) const { return corner[i]; }
};

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

double signed_area(const Polygon2& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size; ++i) twice += cross2(polygon[i], polygon[(i + 1) % polygon.size]);
  return 0.5 * twice;
}

// Sutherland–Hodgman: subject clipped by a counter-clockwise convex polygon.
Polygon2 clip_convex(Polygon2 subject, const Polygon2& clip) {
  for (std::size_t e = 0; e < clip.size && subject.size > 0; ++e) {
    const Eigen::Vector2d p = clip[e], q = clip[(e + 1) % clip.size];
    auto side = [&](const Eigen::Vector2d& x) { return cross2(q - p, x - p); };  // ≥ 0: inside
    Polygon2 output;
    for (std::size_t i = 0; i < subject.size; ++i) {
      const Eigen::Vector2d cur = subject[i], prev = subject[(i + subject.size - 1) % subject.size];
      const double side_cur = side(cur), side_prev = side(prev);
      const bool cur_in = side_cur >= 0.0, prev_in = side_prev >= 0.0;
      if (cur_in != prev_in) {
        // From the two sides' values themselves: one is negative and the other not, so the
        // denominator is never 0 and t lies in [0, 1] (the crossing of nearly collinear edges).
        const double t = side_prev / (side_prev - side_cur);
        output.push_back(prev + t * (cur - prev));
      }
      if (cur_in) output.push_back(cur);
    }
    subject = output;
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
  out.reserve(static_cast<std::size_t>(s.triangles_mm.rows() / 3));
  for (Eigen::Index t = 0; t < s.triangles_mm.rows() / 3; ++t) {
    Triangle2 tri;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d d = s.triangles_mm.row(3 * t + k).transpose() - origin;
      tri.corners.push_back(Eigen::Vector2d(d.dot(u), d.dot(v)));
    }
    if (signed_area(tri.corners) < 0) std::swap(tri.corners.corner[1], tri.corners.corner[2]);
    if (std::abs(signed_area(tri.corners)) < 1e-12) continue;
    tri.lo = tri.corners[0].cwiseMin(tri.corners[1]).cwiseMin(tri.corners[2]);
    tri.hi = tri.corners[0].cwiseMax(tri.corners[1]).cwiseMax(tri.corners[2]);
    out.push_back(tri);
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
    // Cells as one array of triangle indices with offsets (two passes: count, then fill), each
    // cell's triangles in input order.
    first_.assign(static_cast<std::size_t>(cols_) * rows_ + 1, 0);
    for (const Triangle2& t : triangles) visit(t.lo, t.hi, [&](std::size_t cell) { ++first_[cell + 1]; });
    for (std::size_t c = 1; c < first_.size(); ++c) first_[c] += first_[c - 1];
    std::vector<int> next(first_.begin(), first_.end() - 1);
    members_.resize(static_cast<std::size_t>(first_.back()));
    for (std::size_t i = 0; i < triangles.size(); ++i) {
      visit(triangles[i].lo, triangles[i].hi, [&](std::size_t cell) { members_[static_cast<std::size_t>(next[cell]++)] = static_cast<int>(i); });
    }
  }

  // Calls found(index) once for each triangle whose cell range meets the box [lo, hi].
  template <typename Found>
  void candidates(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, Found found) {
    ++query_;
    visit(lo, hi, [&](std::size_t cell) {
      for (int k = first_[cell]; k < first_[cell + 1]; ++k) {
        const int i = members_[static_cast<std::size_t>(k)];
        if (stamp_[i] == query_) continue;
        stamp_[i] = query_;
        found(i);
      }
    });
  }

 private:
  template <typename Visit>
  void visit(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, Visit visit_cell) {
    if (first_.empty()) return;
    auto column = [&](double x) { return std::clamp(static_cast<int>((x - lo_.x()) / cell_), 0, cols_ - 1); };
    auto row = [&](double y) { return std::clamp(static_cast<int>((y - lo_.y()) / cell_), 0, rows_ - 1); };
    for (int c = column(lo.x()); c <= column(hi.x()); ++c) {
      for (int r = row(lo.y()); r <= row(hi.y()); ++r) visit_cell(static_cast<std::size_t>(r) * cols_ + c);
    }
  }

  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero();
  double cell_ = 1.0;
  int cols_ = 0, rows_ = 0;
  std::vector<int> first_;    // cell c holds members_[first_[c] .. first_[c + 1])
  std::vector<int> members_;
  std::vector<unsigned> stamp_;
  unsigned query_ = 0;
};

// The facets of a surface with a closest-point tree over them, for contacts with a curved patch.
struct Facets {
  internal::TreeTriangles triangles;
  std::vector<Eigen::Vector3d> centroid, unit_normal;
  std::vector<double> area_mm2;
  std::vector<Eigen::Index> triangle;  // the surface's triangle each facet is
  internal::TriangleTree tree;

  explicit Facets(const Surface& s) {
    for (Eigen::Index t = 0; t < s.triangles_mm.rows() / 3; ++t) {
      const Eigen::Vector3d a = s.triangles_mm.row(3 * t), b = s.triangles_mm.row(3 * t + 1), c = s.triangles_mm.row(3 * t + 2);
      const Eigen::Vector3d n = (b - a).cross(c - a);
      if (!(n.norm() > 0.0)) continue;
      auto point = [](const Eigen::Vector3d& p) { return internal::TreeKernel::Point_3(p.x(), p.y(), p.z()); };
      triangles.emplace_back(point(a), point(b), point(c));
      centroid.push_back((a + b + c) / 3.0);
      unit_normal.push_back(n.normalized());
      area_mm2.push_back(0.5 * n.norm());
      triangle.push_back(t);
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

// The farthest any triangle corner of s lies from the plane (normal n, offset d), mm.
double farthest_from_plane(const Surface& s, const Eigen::Vector3d& n, double d) {
  return (s.triangles_mm * n - Eigen::VectorXd::Constant(s.triangles_mm.rows(), d)).cwiseAbs().maxCoeff();
}

Box bounding_box(const Surface& s) {
  return {s.triangles_mm.colwise().minCoeff().transpose(), s.triangles_mm.colwise().maxCoeff().transpose()};
}

double box_gap(const Box& a, const Box& b) { return (b.lo - a.hi).cwiseMax(a.lo - b.hi).maxCoeff(); }

// For the curved surface `from`: calls visit(facet, candidate, gap_mm) for each facet that touches
// one of the candidate surfaces — the closest point of the candidate within max_gap_mm of the
// facet's centroid, on a facet that faces it within max_curved_angle_deg — once, for the nearest
// candidate it touches (so a dowel's facet between two sectors of a bore is not counted twice).
template <typename Visit>
void for_each_touching_facet(const Facets& from, const std::vector<std::pair<std::size_t, const Facets*>>& candidates,
                             const ContactOptions& options, Visit visit) {
  const double cos_tolerance = std::cos(options.max_curved_angle_deg * M_PI / 180.0);
  for (std::size_t f = 0; f < from.centroid.size(); ++f) {
    const Eigen::Vector3d& c = from.centroid[f];
    const internal::TreeKernel::Point_3 query(c.x(), c.y(), c.z());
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
    if (best != candidates.size()) visit(f, best, best_gap);
  }
}

// The facets of `from` touching each candidate (for_each_touching_facet), summed per candidate.
std::map<std::size_t, TouchingFacets> touching_facets(const Facets& from, const std::vector<std::pair<std::size_t, const Facets*>>& candidates,
                                                      const ContactOptions& options) {
  std::map<std::size_t, TouchingFacets> out;
  for_each_touching_facet(from, candidates, options, [&](std::size_t f, std::size_t k, double gap) {
    TouchingFacets& t = out[candidates[k].first];
    t.area_mm2 += from.area_mm2[f];
    t.gap_mm += from.area_mm2[f] * gap;
  });
  for (auto& [surface, t] : out) t.gap_mm /= t.area_mm2;
  return out;
}

// Calls visit(piece) with each convex piece of the overlap of a and b projected onto a's plane, in
// a's (axis_u, axis_v) frame about its centroid: the pairwise intersections of their triangles.
template <typename Visit>
void for_each_overlap_piece(const Surface& a, const Surface& b, Visit visit) {
  const std::vector<Triangle2> ta = project(a, a.centroid_mm, a.axis_u, a.axis_v);
  const std::vector<Triangle2> tb = project(b, a.centroid_mm, a.axis_u, a.axis_v);
  TriangleGrid grid(tb);
  for (const Triangle2& x : ta) {
    grid.candidates(x.lo, x.hi, [&](int j) {
      const Triangle2& y = tb[j];
      if ((x.hi.array() < y.lo.array()).any() || (y.hi.array() < x.lo.array()).any()) return;
      const Polygon2 overlap = clip_convex(x.corners, y.corners);
      if (overlap.size >= 3) visit(overlap);
    });
  }
}

}  // namespace

double projected_overlap_area(const Surface& a, const Surface& b) {
  double area = 0.0;
  for_each_overlap_piece(a, b, [&](const Polygon2& piece) { area += std::abs(signed_area(piece)); });
  return area;
}

std::vector<std::vector<Eigen::Vector3d>> projected_overlap_pieces(const Surface& a, const Surface& b) {
  std::vector<std::vector<Eigen::Vector3d>> pieces;
  for_each_overlap_piece(a, b, [&](const Polygon2& piece) {
    std::vector<Eigen::Vector3d> corners;
    for (std::size_t i = 0; i < piece.size; ++i) corners.push_back(a.centroid_mm + piece[i].x() * a.axis_u + piece[i].y() * a.axis_v);
    pieces.push_back(std::move(corners));
  });
  return pieces;
}

std::vector<ContactPoint> contact_patch(const Surface& a, const Surface& b, const ContactOptions& options) {
  std::vector<ContactPoint> points;
  if (!a.curved && !b.curved) {
    std::vector<Eigen::Vector2d> corners;
    for_each_overlap_piece(a, b, [&](const Polygon2& piece) {
      for (std::size_t i = 0; i < piece.size; ++i) corners.push_back(piece[i]);
    });
    for (const Eigen::Vector2d& c : convex_hull(corners)) points.push_back({a.centroid_mm + c.x() * a.axis_u + c.y() * a.axis_v, a.normal});
    return points;
  }
  // The curved side's touching facets, each facet's corners with its normal turned to point from a
  // into b.
  const bool from_a = a.curved;
  const Surface& curved = from_a ? a : b;
  const Facets from(curved), to(from_a ? b : a);
  for_each_touching_facet(from, {{0, &to}}, options, [&](std::size_t f, std::size_t, double) {
    const Eigen::Vector3d normal = from_a ? from.unit_normal[f] : Eigen::Vector3d(-from.unit_normal[f]);
    for (int k = 0; k < 3; ++k) points.push_back({curved.triangles_mm.row(static_cast<Eigen::Index>(3 * from.triangle[f] + k)).transpose(), normal});
  });
  return points;
}

bool SurfaceKey::operator==(const SurfaceKey& o) const {
  return source == o.source && index == o.index && std::memcmp(pose.data(), o.pose.data(), sizeof pose) == 0;
}

namespace {

void hash_key(const SurfaceKey& k, internal::BitHash& h) {
  h.add(static_cast<std::uint64_t>(reinterpret_cast<std::uintptr_t>(k.source)));
  h.add(static_cast<std::uint64_t>(k.index));
  for (double v : k.pose) h.add(v);
}

struct PairKey {
  SurfaceKey a, b;
  bool operator==(const PairKey& o) const { return a == o.a && b == o.b; }
};
struct PairKeyHash {
  std::size_t operator()(const PairKey& k) const {
    internal::BitHash h;
    hash_key(k.a, h);
    hash_key(k.b, h);
    return static_cast<std::size_t>(h.value);
  }
};

// A curved surface with its candidates, in the order find_surface_contacts lists them.
struct CurvedKey {
  SurfaceKey from;
  std::vector<SurfaceKey> candidates;
  bool operator==(const CurvedKey& o) const { return from == o.from && candidates == o.candidates; }
};
struct CurvedKeyHash {
  std::size_t operator()(const CurvedKey& k) const {
    internal::BitHash h;
    hash_key(k.from, h);
    for (const SurfaceKey& c : k.candidates) hash_key(c, h);
    return static_cast<std::size_t>(h.value);
  }
};

struct PlanarAnswer {
  bool contact = false;
  double gap_mm = 0.0, area_mm2 = 0.0;
};

}  // namespace

struct SurfaceContactMemo::Impl {
  std::size_t max_entries;
  ContactOptions options;
  std::unordered_map<PairKey, PlanarAnswer, PairKeyHash> planar;
  // By candidate position: what the curved surface's facets touch.
  std::unordered_map<CurvedKey, std::vector<std::pair<std::size_t, TouchingFacets>>, CurvedKeyHash> curved;

  // Ready for answers under these options: cleared when they differ or when it is full.
  void prepare(const ContactOptions& o) {
    const bool same = o.max_gap_mm == options.max_gap_mm && o.max_angle_deg == options.max_angle_deg &&
                      o.max_curved_angle_deg == options.max_curved_angle_deg && o.min_area_mm2 == options.min_area_mm2;
    if (!same || planar.size() + curved.size() >= max_entries) {
      planar.clear();
      curved.clear();
      options = o;
    }
  }
};

SurfaceContactMemo::SurfaceContactMemo(std::size_t max_entries) : impl_(std::make_unique<Impl>()) { impl_->max_entries = max_entries; }
SurfaceContactMemo::~SurfaceContactMemo() = default;

namespace {

// find_surface_contacts, with answers taken from and kept in memo when there is one.
std::vector<SurfaceContact> contacts_of(const std::vector<Surface>& surfaces, const std::vector<int>& part_of_surface,
                                        const ContactOptions& options, const std::vector<SurfaceKey>* keys,
                                        SurfaceContactMemo::Impl* memo) {
  if (memo) memo->prepare(options);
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
    std::vector<std::size_t> near;
    for (std::size_t b = 0; b < surfaces.size(); ++b) {
      if (part_of_surface[a] != part_of_surface[b] && box_gap(boxes[a], boxes[b]) <= options.max_gap_mm) near.push_back(b);
    }
    if (near.empty()) continue;
    CurvedKey key;
    if (memo) {
      key.from = (*keys)[a];
      for (std::size_t b : near) key.candidates.push_back((*keys)[b]);
      if (const auto known = memo->curved.find(key); known != memo->curved.end()) {
        for (const auto& [k, t] : known->second) touching[a][near[k]] = t;
        continue;
      }
    }
    std::vector<std::pair<std::size_t, const Facets*>> candidates;
    for (std::size_t b : near) candidates.emplace_back(b, facets_of(b));
    touching[a] = touching_facets(*facets_of(a), candidates, options);
    if (memo) {
      std::vector<std::pair<std::size_t, TouchingFacets>> answer;
      for (std::size_t k = 0; k < near.size(); ++k) {
        if (const auto t = touching[a].find(near[k]); t != touching[a].end()) answer.emplace_back(k, t->second);
      }
      memo->curved.emplace(std::move(key), std::move(answer));
    }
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
      // Points of a and b that project onto one point of a's plane lie within their distances from
      // that plane of each other: boxes farther apart than both distances cannot overlap there.
      if (box_gap(boxes[a], boxes[b]) > farthest_from_plane(sa, sa.normal, sa.offset_mm) + farthest_from_plane(sb, sa.normal, sa.offset_mm) + 1e-9) continue;
      const auto measure = [&] {
        PlanarAnswer answer;
        answer.area_mm2 = projected_overlap_area(sa, sb);
        answer.gap_mm = gap;
        answer.contact = answer.area_mm2 >= options.min_area_mm2;
        return answer;
      };
      PlanarAnswer answer;
      if (memo) {
        const PairKey key{(*keys)[a], (*keys)[b]};
        const auto known = memo->planar.find(key);
        answer = known != memo->planar.end() ? known->second : memo->planar.emplace(key, measure()).first->second;
      } else {
        answer = measure();
      }
      if (answer.contact) contacts.push_back({static_cast<int>(a), static_cast<int>(b), answer.gap_mm, answer.area_mm2});
    }
  }
  return contacts;
}

}  // namespace

std::vector<SurfaceContact> find_surface_contacts(const std::vector<Surface>& surfaces,
                                                  const std::vector<int>& part_of_surface,
                                                  const ContactOptions& options) {
  return contacts_of(surfaces, part_of_surface, options, nullptr, nullptr);
}

std::vector<SurfaceContact> find_surface_contacts(const std::vector<Surface>& surfaces, const std::vector<int>& part_of_surface,
                                                  const ContactOptions& options, const std::vector<SurfaceKey>& keys,
                                                  SurfaceContactMemo& memo) {
  if (keys.size() != surfaces.size()) throw std::invalid_argument("find_surface_contacts: one key per surface is needed");
  return contacts_of(surfaces, part_of_surface, options, &keys, &memo.impl());
}

}  // namespace feasiflow::geometry
