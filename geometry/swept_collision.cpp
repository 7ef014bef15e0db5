#include "geometry/swept_collision.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>

#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <unordered_map>
#include <vector>

#include "geometry/internal/bit_hash.h"

namespace feasiflow::geometry {

namespace {

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

std::shared_ptr<Bvh> make_bvh(const std::vector<Eigen::Vector3d>& points, const std::vector<fcl::Triangle>& triangles) {
  auto bvh = std::make_shared<Bvh>();
  bvh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(points.size()));
  bvh->addSubModel(points, triangles);
  bvh->endModel();
  return bvh;
}

// A prism swept by one triangle: its 5 bounding planes (outward normal n, offset d: n·x ≤ d inside).
struct Prism {
  std::array<Eigen::Vector3d, 5> normal;
  std::array<double, 5> offset;
  bool contains(const Eigen::Vector3d& p) const {
    for (int k = 0; k < 5; ++k) {
      if (normal[k].dot(p) > offset[k]) return false;
    }
    return true;
  }
};

struct Solid {
  TriangleMesh mesh;                 // shrunk, own frame
  std::shared_ptr<Bvh> bvh;          // of the shrunk mesh
  Eigen::AlignedBox3d bounds;        // own frame, of the original mesh
};

struct Swept {
  std::shared_ptr<Bvh> bvh;          // boundary of every triangle prism, own frame
  std::vector<Prism> prisms;
};

// A sweep_hits query, exactly: both solids, both poses (3×4 each) and the motion.
struct Query {
  int moving = 0, obstacle = 0;
  std::array<double, 27> values{};
  bool operator==(const Query& o) const {
    return moving == o.moving && obstacle == o.obstacle && std::memcmp(values.data(), o.values.data(), sizeof values) == 0;
  }
};

struct QueryHash {
  std::size_t operator()(const Query& q) const {
    internal::BitHash h;
    h.add(static_cast<std::uint64_t>(q.moving) << 32 | static_cast<std::uint32_t>(q.obstacle));
    for (double v : q.values) h.add(v);
    return static_cast<std::size_t>(h.value);
  }
};

Query query_of(int moving, const Eigen::Isometry3d& moving_pose, const Eigen::Vector3d& motion_mm, int obstacle,
               const Eigen::Isometry3d& obstacle_pose) {
  Query q;
  q.moving = moving;
  q.obstacle = obstacle;
  const Eigen::Matrix<double, 3, 4> a = moving_pose.affine(), b = obstacle_pose.affine();
  std::memcpy(q.values.data(), a.data(), 12 * sizeof(double));
  std::memcpy(q.values.data() + 12, b.data(), 12 * sizeof(double));
  std::memcpy(q.values.data() + 24, motion_mm.data(), 3 * sizeof(double));
  return q;
}

}  // namespace

TriangleMesh shrunk(const TriangleMesh& mesh, double distance_mm) {
  std::vector<std::vector<Eigen::Vector3d>> planes(static_cast<std::size_t>(mesh.vertices_mm.rows()));
  for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f) {
    const Eigen::Vector3d a = mesh.vertices_mm.row(mesh.faces(f, 0)), b = mesh.vertices_mm.row(mesh.faces(f, 1)),
                          c = mesh.vertices_mm.row(mesh.faces(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-12) continue;
    for (int k = 0; k < 3; ++k) {
      auto& list = planes[static_cast<std::size_t>(mesh.faces(f, k))];
      const Eigen::Vector3d unit = n.normalized();
      bool known = false;
      for (const auto& m : list) known = known || m.dot(unit) > 1.0 - 1e-9;
      if (!known) list.push_back(unit);
    }
  }
  TriangleMesh out = mesh;
  for (Eigen::Index v = 0; v < mesh.vertices_mm.rows(); ++v) {
    const auto& list = planes[static_cast<std::size_t>(v)];
    if (list.empty()) continue;
    Eigen::MatrixXd n(static_cast<Eigen::Index>(list.size()), 3);
    for (std::size_t i = 0; i < list.size(); ++i) n.row(static_cast<Eigen::Index>(i)) = list[i].transpose();
    const Eigen::VectorXd rhs = Eigen::VectorXd::Constant(n.rows(), -distance_mm);
    const Eigen::Vector3d delta = n.completeOrthogonalDecomposition().solve(rhs);
    out.vertices_mm.row(v) += delta.transpose();
  }
  return out;
}

struct SweptCollisionChecker::Impl {
  double tolerance_mm;
  std::vector<Solid> solids;
  std::map<std::tuple<int, long, long, long>, Swept> swept;
  std::unordered_map<Query, bool, QueryHash> answers;

  const Swept& sweep(int id, const Eigen::Vector3d& motion_local) {
    // Motions are keyed at 1 µm resolution.
    const auto key = std::make_tuple(id, std::lround(motion_local.x() * 1e3), std::lround(motion_local.y() * 1e3),
                                     std::lround(motion_local.z() * 1e3));
    auto it = swept.find(key);
    if (it != swept.end()) return it->second;
    const TriangleMesh& m = solids[static_cast<std::size_t>(id)].mesh;
    std::vector<Eigen::Vector3d> points;
    std::vector<fcl::Triangle> triangles;
    Swept result;
    auto add_triangle = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
      if ((b - a).cross(c - a).norm() < 1e-9) return;
      const auto base = points.size();
      points.insert(points.end(), {a, b, c});
      triangles.emplace_back(base, base + 1, base + 2);
    };
    for (Eigen::Index f = 0; f < m.faces.rows(); ++f) {
      const Eigen::Vector3d a = m.vertices_mm.row(m.faces(f, 0)), b = m.vertices_mm.row(m.faces(f, 1)),
                            c = m.vertices_mm.row(m.faces(f, 2));
      const Eigen::Vector3d a2 = a + motion_local, b2 = b + motion_local, c2 = c + motion_local;
      add_triangle(a, b, c);
      add_triangle(a2, b2, c2);
      for (auto [p, q, p2, q2] : {std::array<Eigen::Vector3d, 4>{a, b, a2, b2}, std::array<Eigen::Vector3d, 4>{b, c, b2, c2},
                                  std::array<Eigen::Vector3d, 4>{c, a, c2, a2}}) {
        add_triangle(p, q, q2);
        add_triangle(p, q2, p2);
      }
      // The prism as a convex solid, when it has volume.
      const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
      if (std::abs(n.dot(motion_local)) < 1e-9) continue;
      const double side = n.dot(motion_local) > 0 ? 1.0 : -1.0;
      Prism prism;
      prism.normal[0] = -side * n;
      prism.offset[0] = prism.normal[0].dot(a);
      prism.normal[1] = side * n;
      prism.offset[1] = prism.normal[1].dot(a2);
      const std::array<std::pair<Eigen::Vector3d, Eigen::Vector3d>, 3> edges{{{a, b}, {b, c}, {c, a}}};
      const Eigen::Vector3d centroid = (a + b + c) / 3.0 + 0.5 * motion_local;
      for (int k = 0; k < 3; ++k) {
        Eigen::Vector3d e = (edges[k].second - edges[k].first).cross(motion_local).normalized();
        if (e.dot(centroid - edges[k].first) > 0) e = -e;
        prism.normal[2 + k] = e;
        prism.offset[2 + k] = e.dot(edges[k].first);
      }
      result.prisms.push_back(prism);
    }
    result.bvh = make_bvh(points, triangles);
    return swept.emplace(key, std::move(result)).first->second;
  }

  // sweep_hits past its bounds test: a corner of the obstacle inside a prism, or the prisms'
  // boundary crossing its surface (FCL). The corners go first, being cheap: when the obstacle lies
  // wholly inside the swept volume no surfaces cross, and a corner inside means a hit either way
  // (the obstacle inside, or its surface leaving the prism). Of a large obstacle against many
  // prisms, only the first corner is tried (the "wholly inside" case needs no more).
  bool overlaps(int moving, const Eigen::Isometry3d& moving_pose, const Eigen::Vector3d& motion_mm, int obstacle,
                const Eigen::Isometry3d& obstacle_pose) {
    const Eigen::Vector3d motion_local = moving_pose.linear().transpose() * motion_mm;
    const Swept& s = sweep(moving, motion_local);
    const Solid& other = solids[static_cast<std::size_t>(obstacle)];
    const Eigen::Isometry3d obstacle_in_moving = moving_pose.inverse() * obstacle_pose;
    constexpr std::size_t kCornerPrismTests = 20000;
    const Eigen::Index corners = static_cast<std::size_t>(other.mesh.vertices_mm.rows()) * s.prisms.size() <= kCornerPrismTests
                                     ? other.mesh.vertices_mm.rows()
                                     : 1;
    for (Eigen::Index v = 0; v < corners; ++v) {
      const Eigen::Vector3d corner = obstacle_in_moving * Eigen::Vector3d(other.mesh.vertices_mm.row(v).transpose());
      for (const Prism& prism : s.prisms) {
        if (prism.contains(corner)) return true;
      }
    }
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    const fcl::Transform3d tf_moving(moving_pose.matrix()), tf_other(obstacle_pose.matrix());
    return fcl::collide(s.bvh.get(), tf_moving, other.bvh.get(), tf_other, request, result) > 0;
  }
};

SweptCollisionChecker::SweptCollisionChecker(double touch_tolerance_mm) : impl_(std::make_unique<Impl>()) {
  impl_->tolerance_mm = touch_tolerance_mm;
}

SweptCollisionChecker::~SweptCollisionChecker() = default;

int SweptCollisionChecker::add_solid(const TriangleMesh& mesh) {
  Solid solid;
  solid.mesh = shrunk(mesh, impl_->tolerance_mm / 2.0);
  std::vector<Eigen::Vector3d> points;
  std::vector<fcl::Triangle> triangles;
  for (Eigen::Index v = 0; v < solid.mesh.vertices_mm.rows(); ++v) points.push_back(solid.mesh.vertices_mm.row(v).transpose());
  for (Eigen::Index f = 0; f < solid.mesh.faces.rows(); ++f) {
    triangles.emplace_back(solid.mesh.faces(f, 0), solid.mesh.faces(f, 1), solid.mesh.faces(f, 2));
  }
  solid.bvh = make_bvh(points, triangles);
  solid.bounds = Eigen::AlignedBox3d(mesh.vertices_mm.colwise().minCoeff().transpose(),
                                     mesh.vertices_mm.colwise().maxCoeff().transpose());
  impl_->solids.push_back(std::move(solid));
  return static_cast<int>(impl_->solids.size()) - 1;
}

Eigen::AlignedBox3d SweptCollisionChecker::swept_bounds(int solid, const Eigen::Isometry3d& pose,
                                                        const Eigen::Vector3d& motion_mm) const {
  // The box turned by R spans centre ± |R|·half-size: one product instead of eight corners (the
  // planner asks this for every part, approach, grasp and obstacle).
  const Eigen::AlignedBox3d& local = impl_->solids[static_cast<std::size_t>(solid)].bounds;
  const Eigen::Vector3d centre = pose * local.center();
  const Eigen::Vector3d half = pose.linear().cwiseAbs() * (local.sizes() / 2.0);
  Eigen::AlignedBox3d world(centre - half, centre + half);
  world.extend(Eigen::AlignedBox3d(world.min() + motion_mm, world.max() + motion_mm));
  return world;
}

bool SweptCollisionChecker::sweep_hits(int moving, const Eigen::Isometry3d& moving_pose, const Eigen::Vector3d& motion_mm,
                                       int obstacle, const Eigen::Isometry3d& obstacle_pose) {
  // Cheap rejection on bounds, shrunk by the tolerance.
  Eigen::AlignedBox3d a = swept_bounds(moving, moving_pose, motion_mm);
  Eigen::AlignedBox3d b = swept_bounds(obstacle, obstacle_pose, Eigen::Vector3d::Zero());
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(impl_->tolerance_mm / 2.0);
  a = Eigen::AlignedBox3d(a.min() + margin, a.max() - margin);
  b = Eigen::AlignedBox3d(b.min() + margin, b.max() - margin);
  if (!a.intersects(b)) return false;

  const Query query = query_of(moving, moving_pose, motion_mm, obstacle, obstacle_pose);
  if (const auto known = impl_->answers.find(query); known != impl_->answers.end()) return known->second;
  if (impl_->answers.size() >= kMaxMemoisedAnswers) impl_->answers.clear();
  return impl_->answers[query] = impl_->overlaps(moving, moving_pose, motion_mm, obstacle, obstacle_pose);
}

}  // namespace feasiflow::geometry
