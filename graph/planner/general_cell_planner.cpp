#include "graph/planner/general_cell_planner.h"

#include <fmt/format.h>

#include <algorithm>
#include <bitset>
#include <cmath>
#include <deque>
#include <map>
#include <set>
#include <tuple>
#include <unordered_map>

#include "common/input_error.h"
#include "common/stage_log.h"
#include "geometry/convex_hull.h"
#include "geometry/surface_contacts.h"
#include "geometry/swept_collision.h"
#include "graph/planner/grasp_candidates.h"
#include "graph/planner/insertion_directions.h"
#include "graph/planner/static_equilibrium.h"

namespace feasiflow::graph {

namespace {

using Mask = std::uint64_t;
constexpr int kMaxParts = 62;  // the table is one more body, bit n

Mask bit(int i) { return Mask{1} << i; }
int popcount(Mask m) { return static_cast<int>(std::bitset<64>(m).count()); }

struct BudgetExceeded {};

// At most `count` of the points, spread: the first, then each time the one farthest from those
// kept.
std::vector<std::pair<geometry::ContactPoint, bool>> spread_points(const std::vector<std::pair<geometry::ContactPoint, bool>>& points,
                                                                   std::size_t count) {
  if (points.size() <= count) return points;
  std::vector<std::pair<geometry::ContactPoint, bool>> kept{points.front()};
  std::vector<double> distance(points.size(), 1e300);
  while (kept.size() < count) {
    std::size_t farthest = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      distance[i] = std::min(distance[i], (points[i].first.point_mm - kept.back().first.point_mm).squaredNorm());
      if (distance[i] > distance[farthest]) farthest = i;
    }
    kept.push_back(points[farthest]);
  }
  return kept;
}

// The whole input of an equilibrium LP as bytes: the free bodies (index, mass, centre of mass),
// the contacts and joints that touch one, the gravities and options. Still bodies enter only by
// their contacts, so a state keeps its key when a part absent from it moves.
std::string equilibrium_key(const std::vector<RigidBody>& bodies, const std::vector<ContactForcePoint>& contacts,
                            const std::vector<FastenedJoint>& joints, const std::vector<Eigen::Vector3d>& gravities,
                            const EquilibriumOptions& options) {
  std::string key;
  auto put = [&](const auto& value) { key.append(reinterpret_cast<const char*>(&value), sizeof value); };
  auto put_vector = [&](const Eigen::Vector3d& v) { put(v.x()), put(v.y()), put(v.z()); };
  auto is_free = [&](int b) { return !bodies[static_cast<std::size_t>(b)].fixed; };
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    if (bodies[b].fixed) continue;
    put(b), put(bodies[b].mass), put_vector(bodies[b].centre_of_mass_mm);
  }
  put(-1);
  for (const ContactForcePoint& c : contacts) {
    if (!is_free(c.from) && !is_free(c.to)) continue;
    put(c.from), put(c.to), put(c.frictionless), put_vector(c.point_mm), put_vector(c.normal);
  }
  put(-1);
  for (const FastenedJoint& j : joints) {
    if (is_free(j.a) || is_free(j.b)) put(j.a), put(j.b), put_vector(j.point_mm);
  }
  put(-1);
  for (const Eigen::Vector3d& g : gravities) put_vector(g);
  put(options.friction), put(options.pyramid_edges), put(options.tolerance);
  return key;
}

// A held part and the grasp (index into its ordered grasps) an arm holds it by.
using Held = std::vector<std::pair<int, int>>;

struct State {
  Mask placed = 0;
  Held held;  // ascending
  bool operator<(const State& o) const { return placed != o.placed ? placed < o.placed : held < o.held; }
};

}  // namespace

struct GeneralCellPlanner::Impl {
  // A mesh's collision solid and its grasp candidates; a candidate's bodies are registered, and
  // checked against the part itself, when a design first asks for it (a pin has hundreds).
  struct MeshModel {
    int solid = -1;
    Eigen::Vector3d centre_of_mass_local;
    std::vector<GraspCandidate> grasps;
    std::vector<signed char> clear_of_part;     // per grasp: −1 not yet checked, 0 no, 1 yes
    std::vector<std::vector<int>> body_solids;  // per grasp, once checked
  };

  RobotConfig robot;
  geometry::SweptCollisionChecker checker;
  std::map<std::string, MeshModel> models;

  // Equilibria solved for earlier designs, by their LP's whole input: the variants of a design (one
  // part moved) share most of their states' LPs. Cleared when full, to bound the memory.
  std::unordered_map<std::string, EquilibriumResult> equilibria;

  explicit Impl(RobotConfig r) : robot(std::move(r)), checker(robot.touch_tolerance_mm) {}

  EquilibriumResult equilibrium(const std::vector<RigidBody>& bodies, const std::vector<ContactForcePoint>& contacts,
                                const std::vector<FastenedJoint>& joints, const std::vector<Eigen::Vector3d>& gravities,
                                const EquilibriumOptions& options) {
    std::string key = equilibrium_key(bodies, contacts, joints, gravities, options);
    if (auto it = equilibria.find(key); it != equilibria.end()) return it->second;
    if (equilibria.size() >= 20000) equilibria.clear();
    return equilibria[std::move(key)] = static_equilibrium(bodies, contacts, joints, gravities, options);
  }

  MeshModel& model(const geometry::AssemblyGeometry& g, int p) {
    const geometry::PartGeometry& part = g.parts[static_cast<std::size_t>(p)];
    if (auto it = models.find(part.mesh_key); it != models.end()) return it->second;
    MeshModel m;
    const Eigen::Isometry3d to_local = part.pose.inverse();
    const geometry::TriangleMesh local = geometry::transformed(part.world_mesh, to_local);
    m.solid = checker.add_solid(local);
    m.centre_of_mass_local = geometry::volume_centroid(local);
    std::vector<geometry::Surface> surfaces;
    for (int s : part.surfaces) surfaces.push_back(geometry::transformed(g.surfaces[static_cast<std::size_t>(s)], to_local));
    m.grasps = grasp_candidates(surfaces, m.centre_of_mass_local, robot.general);
    m.clear_of_part.assign(m.grasps.size(), -1);
    m.body_solids.resize(m.grasps.size());
    return models.emplace(part.mesh_key, std::move(m)).first->second;
  }

  // Does grasp i keep the gripper's bodies out of the part itself? Registers them on first asking.
  bool grasp_clear_of_part(MeshModel& m, std::size_t i) {
    if (m.clear_of_part[i] < 0) {
      bool clear = true;
      for (const geometry::TriangleMesh& body : m.grasps[i].bodies) {
        m.body_solids[i].push_back(checker.add_solid(body));
        clear = clear && !checker.sweep_hits(m.body_solids[i].back(), Eigen::Isometry3d::Identity(), Eigen::Vector3d::Zero(), m.solid,
                                             Eigen::Isometry3d::Identity());
      }
      m.clear_of_part[i] = clear ? 1 : 0;
    }
    return m.clear_of_part[i] == 1;
  }
};

namespace {

// One design's physics and the straight-path tables, filled as asked.
class Problem {
 public:
  Problem(const geometry::AssemblyGeometry& g, GeneralCellPlanner::Impl& impl) : g_(g), impl_(impl), cell_(impl.robot.general) {
    n_ = static_cast<int>(g.parts.size());
    if (n_ == 0) throw common::InputError(g.name, "parts", "assembly has no parts");
    if (n_ > kMaxParts) throw common::InputError(g.name, "parts", "the general cell's planner handles at most 62 parts");
    table_ = n_;
    Eigen::AlignedBox3d bounds;
    for (int p = 0; p < n_; ++p) {
      const auto& part = g.parts[static_cast<std::size_t>(p)];
      model_.push_back(&impl.model(g, p));
      const auto& v = part.world_mesh.vertices_mm;
      bounds.extend(Eigen::AlignedBox3d(v.colwise().minCoeff().transpose(), v.colwise().maxCoeff().transpose()));
      centre_of_mass_.push_back(part.pose * model_.back()->centre_of_mass_local);
      mass_.push_back(std::max(part.volume_mm3, 1e-9));
      if (part.fixture) fixtures_ |= bit(p);
      if (v.col(2).minCoeff() < -impl.robot.touch_tolerance_mm) below_table_ |= bit(p);
      const auto& fasteners = cell_.fastener_types;
      if (!part.type.empty() && std::find(fasteners.begin(), fasteners.end(), part.type) != fasteners.end()) fasteners_ |= bit(p);
    }
    // Far enough that a part starting there clears every other part (and the table's edge), rounded
    // up to a power of two: designs of about one size then share their swept volumes (a data set
    // builds each catalog part's sweep along each direction once).
    sweep_length_mm_ = std::exp2(std::ceil(std::log2(2.0 * bounds.diagonal().norm() + 10.0)));
    table_pose_ = Eigen::Isometry3d::Identity();
    const double reach = sweep_length_mm_ + bounds.diagonal().norm();
    const Eigen::Vector3d table_lo(bounds.min().x() - reach, bounds.min().y() - reach, -reach), table_hi(bounds.max().x() + reach, bounds.max().y() + reach, 0.0);
    table_solid_ = impl.checker.add_solid(geometry::box_mesh(table_lo, table_hi));
    find_contacts(table_lo, table_hi);
    order_grasps();
    for (int p = 0; p < n_; ++p) directions_.push_back(insertion_directions(normals_by_neighbour_[static_cast<std::size_t>(p)], cell_.sphere_directions));
    part_blockers_.resize(static_cast<std::size_t>(n_));
    for (int p = 0; p < n_; ++p) part_blockers_[static_cast<std::size_t>(p)].resize(directions_[static_cast<std::size_t>(p)].size());
  }

  int parts() const { return n_; }
  int table() const { return table_; }
  Mask all() const { return bit(n_) - 1; }
  Mask fixtures() const { return fixtures_; }
  bool below_table(int p) const { return (below_table_ & bit(p)) != 0; }
  Mask touching(int p) const { return touching_[static_cast<std::size_t>(p)]; }
  const std::string& id(int p) const { return g_.parts[static_cast<std::size_t>(p)].id; }
  std::vector<std::string> names(Mask m) const {
    std::vector<std::string> out;
    for (int p = 0; p < n_; ++p) {
      if (m & bit(p)) out.push_back(id(p));
    }
    if (m & bit(table_)) out.push_back("table");
    return out;
  }
  const std::vector<Eigen::Vector3d>& directions(int p) const { return directions_[static_cast<std::size_t>(p)]; }
  int grasp_count(int p) const { return static_cast<int>(grasp_order_[static_cast<std::size_t>(p)].size()); }
  const GraspCandidate& grasp(int p, int k) const { return model_[static_cast<std::size_t>(p)]->grasps[grasp_index(p, k)]; }

  // Does part p, moved a step along direction d, overlap one of the obstacles `among`?
  bool blocked_at_contact(int p, int d, Mask among) {
    const int solid = model_[static_cast<std::size_t>(p)]->solid;
    Eigen::Isometry3d stepped = pose(p);
    stepped.pretranslate(step_mm() * directions(p)[static_cast<std::size_t>(d)]);
    for (int q = 0; q <= n_; ++q) {
      if (q == p || !(among & bit(q))) continue;
      const int obstacle = q == table_ ? table_solid_ : model_[static_cast<std::size_t>(q)]->solid;
      if (impl_.checker.sweep_hits(solid, stepped, Eigen::Vector3d::Zero(), obstacle, pose(q))) return true;
    }
    return false;
  }
  double step_mm() const { return std::max(1.0, 5.0 * impl_.robot.touch_tolerance_mm); }

  // Which of the obstacles `among` (parts and the table, bit n) part p hits on its way in from
  // direction d. Each obstacle is tested once: first the part a step along d (one static test on
  // the part's own collision model — most blocked directions are blocked at the contact), then the
  // whole path (a swept volume of its own per direction).
  Mask part_blockers(int p, int d, Mask among) {
    Blocking& known = part_blockers_[static_cast<std::size_t>(p)][static_cast<std::size_t>(d)];
    const Mask unknown = among & ~known.tested & ~bit(p);
    if (unknown) {
      const Eigen::Vector3d direction = directions(p)[static_cast<std::size_t>(d)];
      const int solid = model_[static_cast<std::size_t>(p)]->solid;
      Eigen::Isometry3d stepped = pose(p);
      stepped.pretranslate(step_mm() * direction);
      for (int q = 0; q <= n_; ++q) {
        if (!(unknown & bit(q))) continue;
        const int obstacle = q == table_ ? table_solid_ : model_[static_cast<std::size_t>(q)]->solid;
        const bool hit = impl_.checker.sweep_hits(solid, stepped, Eigen::Vector3d::Zero(), obstacle, pose(q)) ||
                         sweep(solid, p, sweep_length_mm_ * direction, q);
        if (hit) known.hit |= bit(q);
      }
      known.tested |= unknown;
    }
    return known.hit & among;
  }
  // Obstacles that the gripper of grasp k of part p overlaps at the part's pose: blocked whatever
  // the direction (checked first, as one static test stands for a sweep per direction).
  Mask grasp_blockers_at_pose(int p, int k) {
    const auto key = std::make_pair(p, k);
    if (auto it = grasp_at_pose_.find(key); it != grasp_at_pose_.end()) return it->second;
    Mask hit = 0;
    for (int body : body_solids(p, k)) {
      for (int q = 0; q <= n_; ++q) {
        if (q != p && !(hit & bit(q)) && sweep(body, p, Eigen::Vector3d::Zero(), q)) hit |= bit(q);
      }
    }
    return grasp_at_pose_[key] = hit;
  }
  // Obstacles that the gripper of grasp k of part p hits on the way in from direction d.
  Mask grasp_blockers(int p, int d, int k) {
    const auto key = std::make_tuple(p, d, k);
    if (auto it = grasp_blockers_.find(key); it != grasp_blockers_.end()) return it->second;
    const Eigen::Vector3d motion = sweep_length_mm_ * directions(p)[static_cast<std::size_t>(d)];
    Mask hit = grasp_blockers_at_pose(p, k);
    for (int body : body_solids(p, k)) {
      for (int q = 0; q <= n_; ++q) {
        if (q != p && !(hit & bit(q)) && sweep(body, p, motion, q)) hit |= bit(q);
      }
    }
    return grasp_blockers_[key] = hit;
  }
  // Does part p with grasp k, coming in from direction d, hit the gripper holding part h by grasp
  // kh?
  bool hits_holding_gripper(int p, int d, int k, int h, int kh) {
    const auto key = std::make_tuple(p, d, k, h, kh);
    if (auto it = held_clash_.find(key); it != held_clash_.end()) return it->second;
    const Eigen::Vector3d motion = sweep_length_mm_ * directions(p)[static_cast<std::size_t>(d)];
    std::vector<int> moving = body_solids(p, k);
    moving.push_back(model_[static_cast<std::size_t>(p)]->solid);
    bool hit = false;
    for (int m : moving) {
      for (int obstacle : body_solids(h, kh)) hit = hit || impl_.checker.sweep_hits(m, pose(p), motion, obstacle, pose(h));
    }
    return held_clash_[key] = hit;
  }

  // Do the placed parts stand with the held ones (and fixtures and the table) kept still?
  // Gravity straight down, then tilted by the margin toward eight directions.
  EquilibriumResult stands(Mask placed, Mask held) {
    const auto key = std::make_pair(placed, held);
    if (auto it = stability_.find(key); it != stability_.end()) return it->second;
    std::vector<RigidBody> bodies(static_cast<std::size_t>(n_ + 1));
    for (int p = 0; p < n_; ++p) {
      bodies[static_cast<std::size_t>(p)] = {mass_[static_cast<std::size_t>(p)], centre_of_mass_[static_cast<std::size_t>(p)],
                                             !(placed & bit(p)) || ((fixtures_ | held) & bit(p)) != 0};
    }
    bodies[static_cast<std::size_t>(n_)] = {1.0, Eigen::Vector3d::Zero(), true};
    const Mask present = placed | bit(table_);
    std::vector<ContactForcePoint> contacts;
    for (const ContactForcePoint& c : contact_points_) {
      if ((present & bit(c.from)) && (present & bit(c.to))) contacts.push_back(c);
    }
    std::vector<FastenedJoint> joints;
    for (const FastenedJoint& j : fastened_) {
      if ((present & bit(j.a)) && (present & bit(j.b))) joints.push_back(j);
    }
    EquilibriumOptions options;
    options.friction = cell_.friction;
    EquilibriumResult result;
    // Every free part standing on its own on still bodies (the table, fixtures, held parts) with
    // its centre of mass inside its footprint there, by the tilt's margin: it all stands with no
    // force between free parts, and no LP is needed (most states of designs laid on a table).
    const Mask still = bit(table_) | (placed & (fixtures_ | held));
    bool each_on_its_own = true;
    for (int p = 0; p < n_ && each_on_its_own; ++p) {
      if (!bodies[static_cast<std::size_t>(p)].fixed) each_on_its_own = stands_on_its_own(p, still);
    }
    if (each_on_its_own) {
      result.stands = true;
      return stability_[key] = result;
    }
    // A free part touching nothing present falls whatever the LP says.
    for (int p = 0; p < n_; ++p) {
      if (!bodies[static_cast<std::size_t>(p)].fixed && !(touching(p) & present)) result.moving.push_back(p);
    }
    // A free part that cannot balance even with all it touches held still falls whatever the
    // others do: a six-row LP, shared by every state with the same neighbours present, settles most
    // falling states (a beam on one of its two posts) without the whole system's LP.
    for (int p = 0; p < n_ && result.moving.empty(); ++p) {
      if (!bodies[static_cast<std::size_t>(p)].fixed && !balances_alone(p, present)) result.moving.push_back(p);
    }
    if (result.moving.empty()) {
      std::vector<Eigen::Vector3d> gravities{Eigen::Vector3d(0, 0, -1)};
      const double tilt = cell_.tilt_margin_deg * M_PI / 180.0;
      for (int k = 0; k < 8 && tilt > 0.0; ++k) {
        const double azimuth = M_PI * k / 4.0;
        gravities.emplace_back(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth), -std::cos(tilt));
      }
      result = impl_.equilibrium(bodies, contacts, joints, gravities, options);
    }
    result.stands = result.moving.empty() && result.stands;
    return stability_[key] = result;
  }

  // Can free part p balance under upright gravity on the present bodies it touches, were they all
  // still? (Necessary for any state with p free; the tolerance is looser than the whole LP's, so
  // that only a clear imbalance decides here.)
  bool balances_alone(int p, Mask present) {
    const auto key = std::make_pair(p, touching(p) & present);
    if (auto it = balances_alone_.find(key); it != balances_alone_.end()) return it->second;
    std::vector<RigidBody> bodies(static_cast<std::size_t>(n_ + 1), RigidBody{1.0, Eigen::Vector3d::Zero(), true});
    bodies[static_cast<std::size_t>(p)] = {mass_[static_cast<std::size_t>(p)], centre_of_mass_[static_cast<std::size_t>(p)], false};
    std::vector<ContactForcePoint> contacts;
    for (const ContactForcePoint& c : contact_points_) {
      if ((c.from == p && (present & bit(c.to))) || (c.to == p && (present & bit(c.from)))) contacts.push_back(c);
    }
    std::vector<FastenedJoint> joints;
    for (const FastenedJoint& j : fastened_) {
      if ((j.a == p && (present & bit(j.b))) || (j.b == p && (present & bit(j.a)))) joints.push_back(j);
    }
    EquilibriumOptions options;
    options.friction = cell_.friction;
    options.tolerance = 1e-4;
    return balances_alone_[key] = impl_.equilibrium(bodies, contacts, joints, {Eigen::Vector3d(0, 0, -1)}, options).stands;
  }

  // The parts that would move in a state that does not stand. The L1 optimum may spread the
  // imbalance over a chain of parts: name those whose holding alone would make the rest stand (the
  // pole, not the base it tips off), when there are such. Only a reason needs this, never the search.
  std::vector<int> moving_parts(Mask placed, Mask held) {
    const EquilibriumResult result = stands(placed, held);
    if (result.stands || result.moving.size() <= 1) return result.moving;
    std::vector<int> culprits;
    for (int q : result.moving) {
      if (stands(placed, held | bit(q)).stands) culprits.push_back(q);
    }
    return culprits.empty() ? result.moving : culprits;
  }

  // Does free part p rest on level faces of still bodies (`still`: the table, placed fixtures and
  // held parts), its centre of mass inside their contact points' hull seen from above by at least
  // the tilt's lever (height × tan margin)?
  bool stands_on_its_own(int p, Mask still) const {
    std::vector<Eigen::Vector2d> footprint;
    double lowest = 1e300;
    for (const ContactForcePoint& c : contact_points_) {
      const int other = c.to == p ? c.from : c.from == p ? c.to : -1;
      if (other < 0 || !(still & bit(other))) continue;
      const double up = c.to == p ? c.normal.z() : -c.normal.z();
      if (up < 0.99985) continue;  // level within 1°
      footprint.emplace_back(c.point_mm.x(), c.point_mm.y());
      lowest = std::min(lowest, c.point_mm.z());
    }
    if (footprint.size() < 3) return false;
    const Eigen::Vector3d& com = centre_of_mass_[static_cast<std::size_t>(p)];
    const double margin = std::max(0.0, com.z() - lowest) * std::tan(cell_.tilt_margin_deg * M_PI / 180.0) + 1e-6;
    // Inside the convex hull by margin: every hull edge (counter-clockwise) has the point to its left
    // at least margin away.
    const std::vector<Eigen::Vector2d> hull = geometry::convex_hull(footprint);
    if (hull.size() < 3) return false;
    auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
    };
    const Eigen::Vector2d c(com.x(), com.y());
    for (std::size_t i = 0; i < hull.size(); ++i) {
      const Eigen::Vector2d edge = hull[(i + 1) % hull.size()] - hull[i];
      if (cross(hull[i], hull[(i + 1) % hull.size()], c) / edge.norm() < margin) return false;
    }
    return true;
  }
  int grasp_index(int p, int k) const { return grasp_order_[static_cast<std::size_t>(p)][static_cast<std::size_t>(k)]; }
  const Eigen::Isometry3d& pose(int p) const { return p == table_ ? table_pose_ : g_.parts[static_cast<std::size_t>(p)].pose; }

 private:
  // Does solid (in part p's frame) moved from p's pose by s·motion, s ∈ [0, 1], hit obstacle q?
  // The table is a half-space below z = 0, and the path is longer than anything stands above it:
  // a solid clear of it at the pose hits it exactly when the path goes down.
  bool sweep(int solid, int p, const Eigen::Vector3d& motion, int q) {
    if (q == table_) {
      return motion.z() < -1e-9 * motion.norm() ||
             impl_.checker.sweep_hits(solid, pose(p), Eigen::Vector3d::Zero(), table_solid_, table_pose_);
    }
    return impl_.checker.sweep_hits(solid, pose(p), motion, model_[static_cast<std::size_t>(q)]->solid, pose(q));
  }
  std::vector<int> body_solids(int p, int k) const { return model_[static_cast<std::size_t>(p)]->body_solids[static_cast<std::size_t>(grasp_index(p, k))]; }

  // Contacts within the clearance between the parts and with the table (a plane at z = 0 under the
  // design), with the points of each contact region for the equilibrium test.
  void find_contacts(const Eigen::Vector3d& table_lo, const Eigen::Vector3d& table_hi) {
    std::vector<geometry::Surface> surfaces = g_.surfaces;
    std::vector<int> part_of = g_.surface_part;
    Eigen::MatrixX3d top(6, 3);
    top << table_lo.x(), table_lo.y(), 0, table_hi.x(), table_lo.y(), 0, table_hi.x(), table_hi.y(), 0,  //
        table_lo.x(), table_lo.y(), 0, table_hi.x(), table_hi.y(), 0, table_lo.x(), table_hi.y(), 0;
    surfaces.push_back(geometry::surface_from_triangles(top, Eigen::Vector3d::UnitZ()));
    part_of.push_back(table_);
    geometry::ContactOptions options;
    options.max_gap_mm = cell_.clearance_mm;
    touching_.assign(static_cast<std::size_t>(n_), 0);
    normals_by_neighbour_.assign(static_cast<std::size_t>(n_), std::vector<std::vector<Eigen::Vector3d>>(static_cast<std::size_t>(n_ + 1)));
    // Points per pair of bodies, over all their surface contacts, spread to at most 16 (a pin in
    // its hole touches in dozens of facets; a dozen points span the same wrenches for the LP).
    std::map<std::pair<int, int>, std::vector<std::pair<geometry::ContactPoint, bool>>> by_pair;
    for (const geometry::SurfaceContact& c : geometry::find_surface_contacts(surfaces, part_of, options)) {
      const int a = part_of[static_cast<std::size_t>(c.surface_a)], b = part_of[static_cast<std::size_t>(c.surface_b)];
      for (const geometry::ContactPoint& point :
           geometry::contact_patch(surfaces[static_cast<std::size_t>(c.surface_a)], surfaces[static_cast<std::size_t>(c.surface_b)], options)) {
        // A loose fit's walls bear without friction (nothing presses them together); a part settles
        // onto the faces under it, which its weight does press.
        const bool loose_wall = std::abs(c.gap_mm) > impl_.robot.touch_tolerance_mm && std::abs(point.normal.z()) < std::sqrt(0.5);
        by_pair[{a, b}].emplace_back(point, loose_wall);
      }
    }
    std::map<std::pair<int, int>, std::pair<Eigen::Vector3d, int>> joint_points;  // fastened pair → (sum of points, count)
    for (const auto& [pair, points] : by_pair) {
      const auto [a, b] = pair;
      if (a < n_) touching_[static_cast<std::size_t>(a)] |= bit(b);
      if (b < n_) touching_[static_cast<std::size_t>(b)] |= bit(a);
      const bool fastened = ((fasteners_ & bit(a)) || (fasteners_ & bit(b))) && a < n_ && b < n_;
      for (const auto& [point, loose_wall] : spread_points(points, 16)) {
        contact_points_.push_back({a, b, point.point_mm, point.normal, loose_wall});
        if (a < n_) normals_by_neighbour_[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)].push_back(point.normal);
        if (b < n_) normals_by_neighbour_[static_cast<std::size_t>(b)][static_cast<std::size_t>(a)].push_back(-point.normal);
        if (fastened) {
          auto& [sum, count] = joint_points.try_emplace({a, b}, Eigen::Vector3d::Zero(), 0).first->second;
          sum += point.point_mm;
          ++count;
        }
      }
    }
    for (const auto& [pair, point] : joint_points) fastened_.push_back({pair.first, pair.second, point.first / point.second});
  }

  // Each part's grasps, those whose gripper comes down from above first (as a person picks a part),
  // the first max_grasps_per_part that keep the gripper out of the part itself.
  void order_grasps() {
    for (int p = 0; p < n_; ++p) {
      GeneralCellPlanner::Impl::MeshModel& m = *model_[static_cast<std::size_t>(p)];
      const auto& grasps = m.grasps;
      std::vector<int> order(grasps.size());
      for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
      const Eigen::Matrix3d rotation = pose(p).linear();
      std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        return (rotation * grasps[static_cast<std::size_t>(a)].approach).z() < (rotation * grasps[static_cast<std::size_t>(b)].approach).z() - 1e-9;
      });
      std::vector<int> kept;
      for (int k : order) {
        if (static_cast<int>(kept.size()) >= cell_.max_grasps_per_part) break;
        if (impl_.grasp_clear_of_part(m, static_cast<std::size_t>(k))) kept.push_back(k);
      }
      grasp_order_.push_back(std::move(kept));
    }
  }

  const geometry::AssemblyGeometry& g_;
  GeneralCellPlanner::Impl& impl_;
  const GeneralCellConfig& cell_;
  int n_ = 0, table_ = 0, table_solid_ = -1;
  double sweep_length_mm_ = 0.0;
  Eigen::Isometry3d table_pose_;
  std::vector<GeneralCellPlanner::Impl::MeshModel*> model_;
  std::vector<Eigen::Vector3d> centre_of_mass_;
  std::vector<double> mass_;
  Mask fixtures_ = 0, below_table_ = 0, fasteners_ = 0;
  std::vector<Mask> touching_;
  std::vector<ContactForcePoint> contact_points_;
  std::vector<FastenedJoint> fastened_;
  std::vector<std::vector<std::vector<Eigen::Vector3d>>> normals_by_neighbour_;
  std::vector<std::vector<Eigen::Vector3d>> directions_;
  std::vector<std::vector<int>> grasp_order_;
  struct Blocking {
    Mask tested = 0, hit = 0;
  };
  std::vector<std::vector<Blocking>> part_blockers_;
  std::map<std::tuple<int, int, int>, Mask> grasp_blockers_;
  std::map<std::pair<int, int>, Mask> grasp_at_pose_;
  std::map<std::tuple<int, int, int, int, int>, bool> held_clash_;
  std::map<std::pair<Mask, Mask>, EquilibriumResult> stability_;
  std::map<std::pair<int, Mask>, bool> balances_alone_;
};

// How a part goes in: the direction's and the grasp's indices.
struct WayIn {
  int direction = -1, grasp = -1;
};

// One move of the search: the part, how it goes in, and the state after it.
struct Move {
  int part = -1;
  WayIn way;
  State next;
};

class Rules {
 public:
  Rules(Problem& problem, int arms) : problem_(problem), arms_(arms) {}

  // The first free way in for part p in state s, or none.
  std::optional<WayIn> way_in(const State& s, int p) {
    const Mask obstacles = s.placed | bit(problem_.table());
    // No grasp clear at the pose itself: no direction needs sweeping.
    bool some_grasp = false;
    for (int k = 0; k < problem_.grasp_count(p) && !some_grasp; ++k) some_grasp = !(problem_.grasp_blockers_at_pose(p, k) & obstacles);
    if (!some_grasp) return std::nullopt;
    for (int d = 0; d < static_cast<int>(problem_.directions(p).size()); ++d) {
      if (problem_.part_blockers(p, d, obstacles)) continue;
      for (int k = 0; k < problem_.grasp_count(p); ++k) {
        if ((problem_.grasp_blockers_at_pose(p, k) & obstacles) || (problem_.grasp_blockers(p, d, k) & obstacles)) continue;
        bool clear = true;
        for (const auto& [h, kh] : s.held) clear = clear && !problem_.hits_holding_gripper(p, d, k, h, kh);
        if (clear) return WayIn{d, k};
      }
    }
    return std::nullopt;
  }

  // Every move from s: each part that rests on something and has a way in, with each set of held
  // parts (kept or the new one, at most arms − 1, none at the end) under which it all stands.
  std::vector<Move> moves(const State& s) {
    std::vector<Move> out;
    for (int p = 0; p < problem_.parts(); ++p) {
      if ((s.placed & bit(p)) || problem_.below_table(p) || !(problem_.touching(p) & (s.placed | bit(problem_.table())))) continue;
      const std::optional<WayIn> way = way_in(s, p);
      if (!way) continue;
      const Mask placed = s.placed | bit(p);
      for (const Held& held : held_options(s, p, way->grasp, placed == problem_.all())) {
        if (problem_.stands(placed, mask_of(held)).stands) out.push_back({p, *way, State{placed, held}});
      }
    }
    return out;
  }

  // Why part p cannot follow in state s.
  BlockedPart blocked(const State& s, int p) {
    BlockedPart b{problem_.id(p), Constraint::below_table, {}};
    if (problem_.below_table(p)) return b;
    b.constraint = Constraint::unsupported;
    if (!(problem_.touching(p) & (s.placed | bit(problem_.table())))) return b;
    b.constraint = Constraint::no_grasp;
    if (problem_.grasp_count(p) == 0) return b;
    const Mask obstacles = s.placed | bit(problem_.table());
    if (const std::optional<WayIn> way = way_in(s, p)) {
      const Mask placed = s.placed | bit(p);
      const auto options = held_options(s, p, way->grasp, placed == problem_.all());
      b.constraint = Constraint::unstable;
      Mask moving = 0;
      for (int q : problem_.moving_parts(placed, mask_of(options.back()))) moving |= bit(q);
      b.parts = problem_.names(moving);
      return b;
    }
    // The fewest obstacles in the way along any direction: of the part itself, or (where the part
    // is clear) of its gripper.
    Mask fewest_part = ~Mask{0}, fewest_gripper = ~Mask{0};
    bool clear_somewhere = false;
    for (int d = 0; d < static_cast<int>(problem_.directions(p).size()); ++d) {
      const Mask hit = problem_.part_blockers(p, d, obstacles);
      if (hit) {
        if (popcount(hit) < popcount(fewest_part)) fewest_part = hit;
        continue;
      }
      clear_somewhere = true;
      for (int k = 0; k < problem_.grasp_count(p); ++k) {
        const Mask at_pose = problem_.grasp_blockers_at_pose(p, k) & obstacles;
        const Mask gripper_hit = at_pose ? at_pose : problem_.grasp_blockers(p, d, k) & obstacles;
        if (gripper_hit && popcount(gripper_hit) < popcount(fewest_gripper)) fewest_gripper = gripper_hit;
      }
    }
    if (!clear_somewhere) {
      b.constraint = Constraint::part_collision;
      b.parts = problem_.names(fewest_part);
    } else if (fewest_gripper == bit(problem_.table())) {
      b.constraint = Constraint::finger_hits_table;
    } else {
      // Clear of the placed parts and the table but not of a holding gripper, or blocked by parts.
      b.constraint = Constraint::gripper_collision;
      b.parts = fewest_gripper == ~Mask{0} ? names_of_held(s) : problem_.names(fewest_gripper);
    }
    return b;
  }

  Mask mask_of(const Held& held) const {
    Mask m = 0;
    for (const auto& [h, k] : held) m |= bit(h);
    return m;
  }

 private:
  // The held sets after placing p by grasp k: subsets of the held parts and p, at most arms − 1,
  // the fewest first (none at the end).
  std::vector<Held> held_options(const State& s, int p, int k, bool last) const {
    Held pool = s.held;
    pool.emplace_back(p, k);
    std::sort(pool.begin(), pool.end());
    std::vector<Held> out;
    const int limit = last ? 0 : arms_ - 1;
    for (int size = 0; size <= std::min<int>(limit, static_cast<int>(pool.size())); ++size) {
      // Subsets of `size` in lexicographic order.
      std::vector<bool> pick(pool.size(), false);
      std::fill(pick.begin(), pick.begin() + size, true);
      do {
        Held h;
        for (std::size_t i = 0; i < pool.size(); ++i) {
          if (pick[i]) h.push_back(pool[i]);
        }
        out.push_back(h);
      } while (std::prev_permutation(pick.begin(), pick.end()));
    }
    return out;
  }
  std::vector<std::string> names_of_held(const State& s) const {
    std::vector<std::string> out;
    for (const auto& [h, k] : s.held) out.push_back(problem_.id(h));
    return out;
  }

  Problem& problem_;
  int arms_;
};

class Search {
 public:
  Search(Rules& rules, Mask all, long budget, long& visited) : rules_(rules), all_(all), budget_(budget), visited_(visited) {}

  const std::vector<Move>& moves(const State& s) {
    auto it = moves_.find(s);
    if (it != moves_.end()) return it->second;
    if (visited_ >= budget_) throw BudgetExceeded{};
    ++visited_;
    return moves_.emplace(s, rules_.moves(s)).first->second;
  }
  bool completes(const State& s) {
    if (s.placed == all_) return true;
    if (auto it = memo_.find(s); it != memo_.end()) return it->second;
    bool ok = false;
    for (const Move& m : moves(s)) {
      if (completes(m.next)) {
        ok = true;
        break;
      }
    }
    return memo_[s] = ok;
  }

 private:
  Rules& rules_;
  Mask all_;
  long budget_;
  long& visited_;
  std::map<State, std::vector<Move>> moves_;
  std::map<State, bool> memo_;
};

PlanStep step_of(Problem& problem, const Move& m) {
  PlanStep step;
  step.part = problem.id(m.part);
  step.approach = Approach::direction;
  step.grasp = m.way.grasp;
  step.from = problem.directions(m.part)[static_cast<std::size_t>(m.way.direction)];
  step.grasp_description = problem.grasp(m.part, m.way.grasp).description;
  for (const auto& [h, k] : m.next.held) step.held.push_back(problem.id(h));
  return step;
}

std::vector<PlanStep> fixture_steps(Problem& problem) {
  std::vector<PlanStep> steps;
  for (int p = 0; p < problem.parts(); ++p) {
    if (!(problem.fixtures() & bit(p))) continue;
    PlanStep step;
    step.part = problem.id(p);
    step.approach = Approach::fixture;
    step.grasp = -1;
    step.grasp_description = "placed by the cell as a fixture";
    steps.push_back(step);
  }
  return steps;
}

// Every complete sequence in part order (each order once), up to max_sequences; a spent budget
// ends the list (truncated), not the verdict.
void list_sequences(Problem& problem, Search& search, const State& start, long max_sequences, PlanResult& result) {
  std::set<std::vector<std::string>> seen;
  std::vector<PlanStep> steps = fixture_steps(problem);
  std::function<void(const State&)> walk = [&](const State& s) {
    if (result.sequences_truncated) return;
    if (s.placed == problem.all()) {
      std::vector<std::string> order;
      for (const PlanStep& step : steps) order.push_back(step.part);
      if (!seen.insert(order).second) return;
      if (static_cast<long>(result.sequences.size()) >= max_sequences) {
        result.sequences_truncated = true;
        return;
      }
      result.sequences.push_back(order);
      result.steps.push_back(steps);
      return;
    }
    for (const Move& m : search.moves(s)) {
      if (!search.completes(m.next)) continue;
      steps.push_back(step_of(problem, m));
      walk(m.next);
      steps.pop_back();
      if (result.sequences_truncated) return;
    }
  };
  try {
    walk(start);
  } catch (const BudgetExceeded&) {
    result.sequences_truncated = true;
  }
}

// The deepest states reachable (breadth first, within the budget), a sequence to each, and why
// each remaining part cannot follow.
void find_blocking_reasons(Problem& problem, Rules& rules, const State& start, long budget, PlanResult& result) {
  std::map<State, std::pair<State, int>> parent;  // state → (previous state, part added)
  std::deque<State> queue{start};
  parent.emplace(start, std::make_pair(start, -1));
  std::vector<State> deepest;
  int depth = -1;
  long explored = 0;
  while (!queue.empty() && explored++ < budget) {
    const State s = queue.front();
    queue.pop_front();
    const int placed = popcount(s.placed);
    if (placed > depth) {
      depth = placed;
      deepest.clear();
    }
    if (placed == depth && deepest.size() < 8) {
      const bool same_parts = std::any_of(deepest.begin(), deepest.end(), [&](const State& d) { return d.placed == s.placed; });
      if (!same_parts) deepest.push_back(s);
    }
    for (const Move& m : rules.moves(s)) {
      if (parent.emplace(m.next, std::make_pair(s, m.part)).second) queue.push_back(m.next);
    }
  }
  const std::vector<PlanStep> fixtures = fixture_steps(problem);
  for (const State& s : deepest) {
    std::vector<std::string> sequence;
    for (State at = s; parent.at(at).second >= 0; at = parent.at(at).first) sequence.insert(sequence.begin(), problem.id(parent.at(at).second));
    for (auto f = fixtures.rbegin(); f != fixtures.rend(); ++f) sequence.insert(sequence.begin(), f->part);
    result.deepest_partial.push_back(sequence);
    std::vector<BlockedPart> blocked;
    for (int p = 0; p < problem.parts(); ++p) {
      if (!(s.placed & bit(p))) blocked.push_back(rules.blocked(s, p));
    }
    result.reasons.push_back(blocked);
  }
}

// The blocking counts over the six axes with every other part placed, as a heuristic sees them
// locally (non-directional blocking): an approach is blocked when the part moved a step along it
// overlaps another part or the table, a grasp when its gripper overlaps one at the pose; grasps
// counted as the search tries them, up to the first that is clear.
BlockingCounts count_blocking(Problem& problem) {
  BlockingCounts c;
  for (int p = 0; p < problem.parts(); ++p) {
    const Mask others = (problem.all() & ~bit(p)) | bit(problem.table());
    bool way_in = false;
    for (int d = 0; d < std::min<int>(6, static_cast<int>(problem.directions(p).size())); ++d) {
      ++c.approaches;
      if (problem.blocked_at_contact(p, d, others)) {
        ++c.blocked_approaches;
        continue;
      }
      for (int k = 0; k < problem.grasp_count(p); ++k) {
        ++c.grasps;
        const bool blocked = (problem.grasp_blockers_at_pose(p, k) & others) != 0;
        c.blocked_grasps += blocked ? 1 : 0;
        way_in = way_in || !blocked;
        if (!blocked) break;
      }
    }
    c.parts_that_cannot_go_last += way_in ? 0 : 1;
  }
  return c;
}

}  // namespace

GeneralCellPlanner::GeneralCellPlanner(RobotConfig robot) : impl_(std::make_unique<Impl>(std::move(robot))) {}
GeneralCellPlanner::~GeneralCellPlanner() = default;

PlanResult GeneralCellPlanner::plan(const geometry::AssemblyGeometry& g, PlanDetail detail) {
  common::StageLog stage(g.name + ": plan (general cell)", common::StageLog::kPerDesignMinimumMs);
  Problem problem(g, *impl_);
  Rules rules(problem, impl_->robot.general.arms);
  PlanResult result;
  result.blocking = count_blocking(problem);
  Search search(rules, problem.all(), impl_->robot.state_budget, result.states_visited);
  const State start{problem.fixtures(), {}};
  try {
    // Fixtures alone stand: the cell holds them.
    result.status = search.completes(start) ? PlanStatus::feasible : PlanStatus::infeasible;
  } catch (const BudgetExceeded&) {
    result.status = PlanStatus::unknown;
  }
  if (detail == PlanDetail::full && result.status == PlanStatus::feasible) {
    list_sequences(problem, search, start, impl_->robot.max_sequences, result);
  } else if (detail == PlanDetail::full) {
    find_blocking_reasons(problem, rules, start, impl_->robot.state_budget, result);
  }
  stage.set_result(std::string(to_string(result.status)) + ", " + std::to_string(result.states_visited) + " states searched");
  return result;
}

BlockingCounts GeneralCellPlanner::blocking_counts(const geometry::AssemblyGeometry& g) {
  Problem problem(g, *impl_);
  return count_blocking(problem);
}

std::optional<std::string> GeneralCellPlanner::check_sequence(const geometry::AssemblyGeometry& g, const std::vector<PlanStep>& steps) {
  // A planner of its own: none of plan()'s tables, caches or collision answers are used.
  GeneralCellPlanner fresh(impl_->robot);
  Problem problem(g, *fresh.impl_);
  const int n = problem.parts();
  if (static_cast<int>(steps.size()) != n) return "the sequence does not place every part";
  State s{0, {}};
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const PlanStep& step = steps[i];
    int p = -1;
    for (int q = 0; q < n; ++q) p = problem.id(q) == step.part ? q : p;
    const std::string at = "step " + std::to_string(i + 1) + " (" + step.part + "): ";
    if (p < 0) return "unknown part " + step.part;
    if (s.placed & bit(p)) return at + "placed twice";
    const bool fixture = (problem.fixtures() & bit(p)) != 0;
    if (fixture != (step.approach == Approach::fixture)) return at + (fixture ? "a fixture must be placed by the cell" : "only fixtures are placed by the cell");
    if (fixture) {
      if ((s.placed & ~problem.fixtures()) != 0) return at + "a fixture comes after a part";
      s.placed |= bit(p);
      continue;
    }
    if ((problem.fixtures() & ~s.placed) != 0) return at + "a part comes before a fixture";
    if (problem.below_table(p)) return at + "it reaches below the table";
    if (!(problem.touching(p) & (s.placed | bit(problem.table())))) return at + "it rests on nothing";
    int d = -1;
    for (int k = 0; k < static_cast<int>(problem.directions(p).size()); ++k) {
      if (problem.directions(p)[static_cast<std::size_t>(k)].dot(step.from) > 1.0 - 1e-9) d = k;
    }
    if (d < 0) return at + "its direction is not one the cell tries";
    if (step.grasp < 0 || step.grasp >= problem.grasp_count(p)) return at + "no such grasp";
    const Mask obstacles = s.placed | bit(problem.table());
    if (const Mask hit = problem.part_blockers(p, d, obstacles)) return at + "the part hits " + problem.names(hit).front();
    if (const Mask hit = problem.grasp_blockers(p, d, step.grasp) & obstacles) return at + "the gripper hits " + problem.names(hit).front();
    for (const auto& [h, kh] : s.held) {
      if (problem.hits_holding_gripper(p, d, step.grasp, h, kh)) return at + "it hits the gripper holding " + problem.id(h);
    }
    Held held;
    for (const std::string& id : step.held) {
      int h = -1;
      for (int q = 0; q < n; ++q) h = problem.id(q) == id ? q : h;
      if (h == p) {
        held.emplace_back(p, step.grasp);
        continue;
      }
      const auto kept = std::find_if(s.held.begin(), s.held.end(), [&](const auto& x) { return x.first == h; });
      if (kept == s.held.end()) return at + "it holds " + id + ", which no arm held";
      held.push_back(*kept);
    }
    std::sort(held.begin(), held.end());
    s.placed |= bit(p);
    if (static_cast<int>(held.size()) > impl_->robot.general.arms - 1) return at + "more parts held than the free arms";
    if (s.placed == problem.all() && !held.empty()) return at + "an arm still holds a part at the end";
    Mask held_mask = 0;
    for (const auto& [h, k] : held) held_mask |= bit(h);
    if (!problem.stands(s.placed, held_mask).stands) {
      std::vector<std::string> moving;
      for (int q : problem.moving_parts(s.placed, held_mask)) moving.push_back(problem.id(q));
      return at + "it does not stand (" + fmt::format("{}", fmt::join(moving, ", ")) + " would move)";
    }
    s.held = held;
  }
  return std::nullopt;
}

}  // namespace feasiflow::graph
