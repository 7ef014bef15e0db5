#include "graph/planner/static_equilibrium.h"

#include <glpk.h>

#include <cmath>
#include <memory>
#include <stdexcept>

namespace feasiflow::graph {

namespace {

// Two unit vectors spanning the plane normal to n.
std::pair<Eigen::Vector3d, Eigen::Vector3d> tangents(const Eigen::Vector3d& n) {
  const Eigen::Vector3d helper = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d t1 = n.cross(helper).normalized();
  return {t1, n.cross(t1)};
}

struct ProblemDeleter {
  void operator()(glp_prob* p) const { glp_delete_prob(p); }
};

}  // namespace

EquilibriumResult static_equilibrium(const std::vector<RigidBody>& bodies, const std::vector<ContactForcePoint>& contacts,
                                     const std::vector<FastenedJoint>& joints, const std::vector<Eigen::Vector3d>& gravities,
                                     const EquilibriumOptions& options) {
  EquilibriumResult result;
  // Rows: six per free body (force, then torque about its centre of mass divided by a length scale,
  // so that both are in units of weight). Weights relative to the free bodies' mean.
  std::vector<int> row_of(bodies.size(), -1);
  int free_bodies = 0;
  double total_mass = 0.0;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    if (bodies[b].fixed) continue;
    row_of[b] = 6 * free_bodies++;
    total_mass += bodies[b].mass;
  }
  if (free_bodies == 0) {
    result.stands = true;
    return result;
  }
  const double mean_mass = total_mass / free_bodies;
  double length = 1.0;
  for (const ContactForcePoint& c : contacts) {
    for (int b : {c.from, c.to}) {
      if (row_of[static_cast<std::size_t>(b)] >= 0) length = std::max(length, (c.point_mm - bodies[static_cast<std::size_t>(b)].centre_of_mass_mm).norm());
    }
  }
  for (const FastenedJoint& j : joints) {
    for (int b : {j.a, j.b}) {
      if (row_of[static_cast<std::size_t>(b)] >= 0) length = std::max(length, (j.point_mm - bodies[static_cast<std::size_t>(b)].centre_of_mass_mm).norm());
    }
  }

  std::unique_ptr<glp_prob, ProblemDeleter> lp(glp_create_prob());
  glp_set_obj_dir(lp.get(), GLP_MIN);
  const int rows = 6 * free_bodies;
  glp_add_rows(lp.get(), rows);
  // Σ forces = −weight; Σ torques about the centre of mass = 0.
  auto set_weights = [&](const Eigen::Vector3d& gravity) {
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      if (row_of[b] < 0) continue;
      const Eigen::Vector3d weight = bodies[b].mass / mean_mass * gravity;
      for (int k = 0; k < 6; ++k) {
        const double rhs = k < 3 ? -weight[k] : 0.0;
        glp_set_row_bnds(lp.get(), row_of[b] + k + 1, GLP_FX, rhs, rhs);
      }
    }
  };
  std::vector<int> ia{0}, ja{0};
  std::vector<double> ar{0.0};
  int columns = 0;
  // A column of a wrench applied to body b at point p along direction f (sign ±1).
  auto add_entries = [&](int column, int body, const Eigen::Vector3d& p, const Eigen::Vector3d& force, const Eigen::Vector3d& torque_extra) {
    const int row = row_of[static_cast<std::size_t>(body)];
    if (row < 0) return;
    const Eigen::Vector3d torque = ((p - bodies[static_cast<std::size_t>(body)].centre_of_mass_mm).cross(force) + torque_extra) / length;
    for (int k = 0; k < 3; ++k) {
      if (force[k] != 0.0) ia.push_back(row + k + 1), ja.push_back(column), ar.push_back(force[k]);
      if (torque[k] != 0.0) ia.push_back(row + 3 + k + 1), ja.push_back(column), ar.push_back(torque[k]);
    }
  };
  auto new_column = [&](bool free) {
    glp_add_cols(lp.get(), 1);
    ++columns;
    if (free) glp_set_col_bnds(lp.get(), columns, GLP_FR, 0.0, 0.0);
    else glp_set_col_bnds(lp.get(), columns, GLP_LO, 0.0, 0.0);
    return columns;
  };
  const int edges = std::max(3, options.pyramid_edges);
  for (const ContactForcePoint& c : contacts) {
    if (row_of[static_cast<std::size_t>(c.from)] < 0 && row_of[static_cast<std::size_t>(c.to)] < 0) continue;
    const auto [t1, t2] = tangents(c.normal);
    for (int e = 0; e < (c.frictionless ? 1 : edges); ++e) {
      const double angle = 2.0 * M_PI * e / edges;
      const double friction = c.frictionless ? 0.0 : options.friction;
      const Eigen::Vector3d f = c.normal + friction * (std::cos(angle) * t1 + std::sin(angle) * t2);
      const int column = new_column(false);
      add_entries(column, c.to, c.point_mm, f, Eigen::Vector3d::Zero());
      add_entries(column, c.from, c.point_mm, -f, Eigen::Vector3d::Zero());
    }
  }
  for (const FastenedJoint& j : joints) {
    if (row_of[static_cast<std::size_t>(j.a)] < 0 && row_of[static_cast<std::size_t>(j.b)] < 0) continue;
    for (int k = 0; k < 6; ++k) {
      const int column = new_column(true);
      const Eigen::Vector3d force = k < 3 ? Eigen::Vector3d(Eigen::Vector3d::Unit(k)) : Eigen::Vector3d(Eigen::Vector3d::Zero());
      const Eigen::Vector3d torque = k < 3 ? Eigen::Vector3d(Eigen::Vector3d::Zero()) : Eigen::Vector3d(Eigen::Vector3d::Unit(k - 3) * length);
      add_entries(column, j.b, j.point_mm, force, torque);
      add_entries(column, j.a, j.point_mm, -force, -torque);
    }
  }
  // Imbalance: two slack columns per row, the objective their sum.
  const int first_slack = columns + 1;
  for (int r = 1; r <= rows; ++r) {
    for (const double sign : {1.0, -1.0}) {
      const int column = new_column(false);
      glp_set_obj_coef(lp.get(), column, 1.0);
      ia.push_back(r), ja.push_back(column), ar.push_back(sign);
    }
  }
  glp_load_matrix(lp.get(), static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());
  glp_smcp parameters;
  glp_init_smcp(&parameters);
  parameters.msg_lev = GLP_MSG_OFF;
  // No presolve: GLPK 5.0's presolver reported a feasible two-body stack as out of balance (and
  // without it each solve starts from the last basis).
  parameters.presolve = GLP_OFF;
  for (const Eigen::Vector3d& gravity : gravities) {
    set_weights(gravity);
    const int code = glp_simplex(lp.get(), &parameters);
    if (code != 0 || glp_get_status(lp.get()) != GLP_OPT) throw std::runtime_error("static_equilibrium: the LP solver failed (GLPK code " + std::to_string(code) + ")");
    result.imbalance = glp_get_obj_val(lp.get()) / free_bodies;
    result.stands = result.imbalance <= options.tolerance;
    if (result.stands) continue;
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      if (row_of[b] < 0) continue;
      double slack = 0.0;
      for (int k = 0; k < 12; ++k) slack += glp_get_col_prim(lp.get(), first_slack + 2 * row_of[b] + k);
      if (slack > options.tolerance) result.moving.push_back(static_cast<int>(b));
    }
    return result;
  }
  return result;
}

}  // namespace feasiflow::graph
