#include "graph/planner/insertion_directions.h"

#include <cmath>

namespace feasiflow::graph {

namespace {

constexpr double kSameDirection = 0.99996;  // cos 0.5°

void add_unique(std::vector<Eigen::Vector3d>& directions, const Eigen::Vector3d& d) {
  if (!(d.norm() > 1e-9)) return;
  const Eigen::Vector3d unit = d.normalized();
  for (const Eigen::Vector3d& known : directions) {
    if (known.dot(unit) > kSameDirection) return;
  }
  directions.push_back(unit);
}

// Distinct unit normals (within 0.5°).
std::vector<Eigen::Vector3d> distinct(const std::vector<Eigen::Vector3d>& normals) {
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3d& n : normals) add_unique(out, n);
  return out;
}

// The extreme rays of the cone {d : d·n ≤ 0 for every n}, among the candidates the header names.
void add_cone_rays(std::vector<Eigen::Vector3d>& directions, const std::vector<Eigen::Vector3d>& normals) {
  auto leaves = [&](const Eigen::Vector3d& d) {
    for (const Eigen::Vector3d& n : normals) {
      if (d.dot(n) > 1e-6) return false;
    }
    return true;
  };
  std::vector<Eigen::Vector3d> candidates;
  for (const Eigen::Vector3d& n : normals) {
    candidates.push_back(-n);
    // Along the face: the axes with their component along n taken away.
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d along = Eigen::Vector3d::Unit(k) - n[k] * n;
      if (along.norm() > 1e-6) candidates.push_back(along.normalized()), candidates.push_back(-along.normalized());
    }
  }
  for (std::size_t i = 0; i < normals.size(); ++i) {
    for (std::size_t j = i + 1; j < normals.size(); ++j) {
      const Eigen::Vector3d ray = normals[i].cross(normals[j]);
      if (ray.norm() > 1e-6) candidates.push_back(ray.normalized()), candidates.push_back(-ray.normalized());
    }
  }
  for (const Eigen::Vector3d& d : candidates) {
    if (leaves(d)) add_unique(directions, d);
  }
}

}  // namespace

std::vector<Eigen::Vector3d> insertion_directions(const std::vector<std::vector<Eigen::Vector3d>>& normals_by_neighbour, int sphere_points) {
  std::vector<Eigen::Vector3d> directions;
  for (const Eigen::Vector3d& axis : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0),
                                      Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0, 0, -1)}) {
    add_unique(directions, axis);
  }
  std::vector<Eigen::Vector3d> all;
  for (const auto& group : normals_by_neighbour) {
    const std::vector<Eigen::Vector3d> normals = distinct(group);
    add_cone_rays(directions, normals);
    all.insert(all.end(), normals.begin(), normals.end());
  }
  add_cone_rays(directions, distinct(all));
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < sphere_points; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / sphere_points;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    add_unique(directions, Eigen::Vector3d(r * std::cos(golden * k), r * std::sin(golden * k), z));
  }
  return directions;
}

}  // namespace feasiflow::graph
