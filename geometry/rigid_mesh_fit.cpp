#include "geometry/rigid_mesh_fit.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "geometry/internal/triangle_tree.h"

namespace feasiflow::geometry {

namespace {


constexpr int kSurfaceSamples = 1500;  // besides the vertices: enough to see a missing hole or chamfer
constexpr int kMaxVertexSamples = 4000;
constexpr int kFirstSamples = 16;      // to rank every start…
constexpr int kCoarseSamples = 64;     // …and the best kRankedStarts of them again
constexpr int kRankedStarts = 64;
constexpr int kFitSamples = 400;       // for the closest-point iterations
constexpr int kRefinedStarts = 8;
constexpr int kMaxIterations = 40;
constexpr double kStepDeg = 15.0;      // turns tried about an axis of equal moments
constexpr double kEqualMoments = 0.05; // relative difference of two RMS extents counted as equal
constexpr double kSizeMismatch = 0.10; // relative difference in area or extent that no motion closes

internal::TreeKernel::Point_3 point_of(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

// The rotation by angle (rad) about unit axis.
Eigen::Matrix3d turn(const Eigen::Vector3d& axis, double angle) { return Eigen::AngleAxisd(angle, axis).toRotationMatrix(); }

// The 24 proper signed permutation matrices: every way to map one orthonormal frame's axes onto another's.
const std::vector<Eigen::Matrix3d>& signed_permutations() {
  static const std::vector<Eigen::Matrix3d> all = [] {
    std::vector<Eigen::Matrix3d> out;
    std::array<int, 3> order{0, 1, 2};
    do {
      for (int signs = 0; signs < 8; ++signs) {
        Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
        for (int i = 0; i < 3; ++i) m(i, order[static_cast<std::size_t>(i)]) = (signs >> i & 1) != 0 ? -1.0 : 1.0;
        if (m.determinant() > 0.0) out.push_back(m);
      }
    } while (std::next_permutation(order.begin(), order.end()));
    return out;
  }();
  return all;
}

// Rotations spread over all of SO(3), about 20–30° apart: 100 directions on a Fibonacci sphere for
// where +z goes, 12 turns about it.
const std::vector<Eigen::Matrix3d>& spread_rotations() {
  static const std::vector<Eigen::Matrix3d> all = [] {
    std::vector<Eigen::Matrix3d> out;
    constexpr int directions = 100;
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    for (int k = 0; k < directions; ++k) {
      const double z = 1.0 - 2.0 * (k + 0.5) / directions, r = std::sqrt(std::max(0.0, 1.0 - z * z));
      const Eigen::Vector3d d(r * std::cos(golden * k), r * std::sin(golden * k), z);
      const Eigen::Matrix3d tilt = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d).toRotationMatrix();
      for (int j = 0; j < 12; ++j) out.push_back(tilt * turn(Eigen::Vector3d::UnitZ(), j * M_PI / 6.0));
    }
    return out;
  }();
  return all;
}

// The best rigid motion taking points p onto points q (least squares, proper rotation).
Eigen::Isometry3d point_to_point_step(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Vector3d>& q,
                                      const std::vector<Eigen::Vector3d>&) {
  Eigen::Vector3d pc = Eigen::Vector3d::Zero(), qc = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    pc += p[i];
    qc += q[i];
  }
  pc /= static_cast<double>(p.size());
  qc /= static_cast<double>(q.size());
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) h += (p[i] - pc) * (q[i] - qc).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d fix = Eigen::Matrix3d::Identity();
  fix(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = svd.matrixV() * fix * svd.matrixU().transpose();
  t.translation() = qc - t.linear() * pc;
  return t;
}

// One Gauss-Newton step of point-to-plane ICP: the small motion (rotation vector ω, shift t) that
// best moves points p onto the planes through q with normals n, Σ ((p + ω×p + t − q)·n)², damped so
// that directions no plane constrains (a cylinder's turn about its axis) stay still.
Eigen::Isometry3d point_to_plane_step(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Vector3d>& q,
                                      const std::vector<Eigen::Vector3d>& n) {
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& x : p) centre += x;
  centre /= static_cast<double>(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    Eigen::Matrix<double, 6, 1> row;
    row << (p[i] - centre).cross(n[i]), n[i];
    a += row * row.transpose();
    b += row * (q[i] - p[i]).dot(n[i]);
  }
  a.diagonal().array() += 1e-9 * (a.trace() + 1.0);
  const Eigen::Matrix<double, 6, 1> x = a.ldlt().solve(b);
  const Eigen::Vector3d omega = x.head<3>();
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  if (omega.norm() > 0.0) step.linear() = Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
  // Turned about the points' centre (better conditioned than about the origin), then shifted.
  step.translation() = centre - step.linear() * centre + x.tail<3>();
  return step;
}

// Every stride-th element of points, at most count of them.
std::vector<Eigen::Vector3d> evenly_chosen(const std::vector<Eigen::Vector3d>& points, int count) {
  const std::size_t n = points.size(), want = std::min<std::size_t>(n, static_cast<std::size_t>(count));
  std::vector<Eigen::Vector3d> out;
  out.reserve(want);
  for (std::size_t k = 0; k < want; ++k) out.push_back(points[k * n / want]);
  return out;
}

}  // namespace

struct RigidShape::Impl {
  internal::TreeTriangles triangles;
  internal::TriangleTree tree;
  std::vector<Eigen::Vector3d> samples;  // vertices (at most kMaxVertexSamples), then surface points
  std::vector<Eigen::Vector3d> fit_samples, coarse_samples, first_samples;
  double area_mm2 = 0.0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d rms_extent_mm = Eigen::Vector3d::Zero();  // per principal axis, ascending
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();       // principal axes (columns), a proper frame

  double squared_distance(const Eigen::Vector3d& p) const { return tree.squared_distance(point_of(p)); }
  // The closest point to p on the surface and the unit normal of its triangle.
  std::pair<Eigen::Vector3d, Eigen::Vector3d> closest(const Eigen::Vector3d& p) const {
    const auto [c, primitive] = tree.closest_point_and_primitive(point_of(p));
    const internal::TreeKernel::Vector_3 n = primitive->supporting_plane().orthogonal_vector();
    return {{c.x(), c.y(), c.z()}, Eigen::Vector3d(n.x(), n.y(), n.z()).normalized()};
  }
};

RigidShape::RigidShape(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  std::vector<double> cumulative_area;
  std::vector<std::array<Eigen::Vector3d, 3>> corners;
  Eigen::Matrix3d second_moment = Eigen::Matrix3d::Zero();
  for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f) {
    const Eigen::Vector3d a = mesh.vertices_mm.row(mesh.faces(f, 0)), b = mesh.vertices_mm.row(mesh.faces(f, 1)),
                          c = mesh.vertices_mm.row(mesh.faces(f, 2));
    const double area = 0.5 * (b - a).cross(c - a).norm();
    if (!(area > 0.0)) continue;
    s.triangles.emplace_back(point_of(a), point_of(b), point_of(c));
    corners.push_back({a, b, c});
    s.area_mm2 += area;
    cumulative_area.push_back(s.area_mm2);
    const Eigen::Vector3d sum = a + b + c;
    s.centroid += area * sum / 3.0;
    // ∫ x xᵀ dA over a triangle: A/12 · (a aᵀ + b bᵀ + c cᵀ + s sᵀ), s = a + b + c.
    second_moment += area / 12.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
  }
  if (s.triangles.empty()) throw std::invalid_argument("RigidShape: the mesh has no triangle of non-zero area");
  s.centroid /= s.area_mm2;
  const Eigen::Matrix3d covariance = second_moment / s.area_mm2 - s.centroid * s.centroid.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  s.rms_extent_mm = eigen.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  s.axes = eigen.eigenvectors();
  if (s.axes.determinant() < 0.0) s.axes.col(2) *= -1.0;
  s.tree.insert(s.triangles.begin(), s.triangles.end());
  s.tree.accelerate_distance_queries();

  const Eigen::Index vertices = mesh.vertices_mm.rows();
  const Eigen::Index vertex_stride = std::max<Eigen::Index>(1, (vertices + kMaxVertexSamples - 1) / kMaxVertexSamples);
  for (Eigen::Index v = 0; v < vertices; v += vertex_stride) s.samples.push_back(mesh.vertices_mm.row(v).transpose());
  // Area-weighted, stratified along the triangles, barycentric coordinates from the R2 sequence.
  for (int k = 0; k < kSurfaceSamples; ++k) {
    const double at = (k + 0.5) / kSurfaceSamples * s.area_mm2;
    const std::size_t t = std::min<std::size_t>(
        corners.size() - 1, static_cast<std::size_t>(std::upper_bound(cumulative_area.begin(), cumulative_area.end(), at) - cumulative_area.begin()));
    double u = std::fmod(0.5 + k * 0.7548776662466927, 1.0), w = std::fmod(0.5 + k * 0.5698402909980532, 1.0);
    if (u + w > 1.0) {
      u = 1.0 - u;
      w = 1.0 - w;
    }
    const auto& [a, b, c] = corners[t];
    s.samples.push_back(a + u * (b - a) + w * (c - a));
  }
  // The surface points come last and spread evenly, so the coarser sets take from them.
  const std::vector<Eigen::Vector3d> surface(s.samples.end() - kSurfaceSamples, s.samples.end());
  s.fit_samples = evenly_chosen(surface, kFitSamples);
  s.coarse_samples = evenly_chosen(surface, kCoarseSamples);
  s.first_samples = evenly_chosen(surface, kFirstSamples);
}

RigidShape::~RigidShape() = default;
RigidShape::RigidShape(RigidShape&&) noexcept = default;
RigidShape& RigidShape::operator=(RigidShape&&) noexcept = default;

double RigidShape::area_mm2() const { return impl_->area_mm2; }

RigidFit fit_rigidly(const RigidShape& mesh_shape, const RigidShape& reference_shape, double good_enough_mm) {
  const RigidShape::Impl& m = *mesh_shape.impl_;
  const RigidShape::Impl& r = *reference_shape.impl_;
  RigidFit best;
  const auto differ = [](double x, double y, double slack) { return std::abs(x - y) > kSizeMismatch * std::max(x, y) + slack; };
  if (differ(m.area_mm2, r.area_mm2, 0.0)) return best;
  for (int i = 0; i < 3; ++i) {
    if (differ(m.rms_extent_mm(i), r.rms_extent_mm(i), 1.0)) return best;
  }

  // Starts: reference's principal frame onto the mesh's, every signed permutation, with turns
  // about the axes whose moments do not tell them apart.
  const auto equal = [&](int i, int j) {
    return std::abs(r.rms_extent_mm(i) - r.rms_extent_mm(j)) <= kEqualMoments * std::max(r.rms_extent_mm(i), r.rms_extent_mm(j));
  };
  std::vector<Eigen::Matrix3d> turns;
  if (equal(0, 1) && equal(1, 2)) {
    turns = spread_rotations();
  } else {
    const int axis = equal(0, 1) ? 2 : equal(1, 2) ? 0 : -1;
    const int steps = axis < 0 ? 1 : static_cast<int>(std::lround(360.0 / kStepDeg));
    for (int k = 0; k < steps; ++k) {
      turns.push_back(axis < 0 ? Eigen::Matrix3d::Identity() : turn(Eigen::Vector3d::Unit(axis), k * kStepDeg * M_PI / 180.0));
    }
  }
  const std::vector<Eigen::Matrix3d> just_one{Eigen::Matrix3d::Identity()};
  const std::vector<Eigen::Matrix3d>& permutations = turns.size() > 100 ? just_one : signed_permutations();
  std::vector<std::pair<double, Eigen::Isometry3d>> starts;
  for (const Eigen::Matrix3d& s : permutations) {
    for (const Eigen::Matrix3d& q : turns) {
      Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
      t.linear() = m.axes * s * q * r.axes.transpose();
      t.translation() = m.centroid - t.linear() * r.centroid;
      starts.emplace_back(0.0, t);
    }
  }
  // Ranked by mean squared distance on few samples, the best of them again on more.
  const auto rank = [&](const std::vector<Eigen::Vector3d>& samples, std::size_t keep) {
    for (auto& [sum, t] : starts) {
      sum = 0.0;
      for (const Eigen::Vector3d& p : samples) sum += m.squared_distance(t * p);
    }
    keep = std::min(keep, starts.size());
    std::partial_sort(starts.begin(), starts.begin() + static_cast<std::ptrdiff_t>(keep), starts.end(),
                      [](const auto& a, const auto& b) { return a.first < b.first; });
    starts.resize(keep);
  };
  if (starts.size() > kRankedStarts) rank(r.first_samples, kRankedStarts);
  rank(r.coarse_samples, kRefinedStarts);

  // Point-to-point steps find the basin from a start up to half a step away; point-to-plane steps
  // then converge fast where point-to-point would creep along flat faces.
  std::vector<Eigen::Vector3d> moved(r.fit_samples.size()), nearest(moved.size()), normal(moved.size());
  const auto squared_error = [&](const Eigen::Isometry3d& t) {
    double sum = 0.0;
    for (std::size_t i = 0; i < r.fit_samples.size(); ++i) {
      moved[i] = t * r.fit_samples[i];
      std::tie(nearest[i], normal[i]) = m.closest(moved[i]);
      sum += (nearest[i] - moved[i]).squaredNorm();
    }
    return sum;
  };
  for (std::size_t k = 0; k < starts.size() && !(best.deviation_mm <= good_enough_mm); ++k) {
    Eigen::Isometry3d t = starts[k].second;
    double error = squared_error(t);
    for (const auto step : {&point_to_point_step, &point_to_plane_step}) {
      for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
        const Eigen::Isometry3d next = step(moved, nearest, normal) * t;
        const double next_error = squared_error(next);
        if (!(next_error < error)) break;
        const bool converged = error - next_error <= 1e-9 * error;
        t = next;
        error = next_error;
        if (converged) break;
      }
      squared_error(t);  // moved, nearest and normal of t again for the next kind of step
    }
    double deviation_squared = 0.0;
    for (const Eigen::Vector3d& p : r.samples) deviation_squared = std::max(deviation_squared, m.squared_distance(t * p));
    const Eigen::Isometry3d back = t.inverse();
    for (const Eigen::Vector3d& p : m.samples) deviation_squared = std::max(deviation_squared, r.squared_distance(back * p));
    const double deviation = std::sqrt(deviation_squared);
    if (deviation < best.deviation_mm) best = {t, deviation};
  }
  return best;
}

}  // namespace feasiflow::geometry
