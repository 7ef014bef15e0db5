#include "graph/planner/assembly_planner.h"

#include <algorithm>
#include <array>
#include <bitset>
#include <cmath>
#include <deque>
#include <map>
#include <unordered_map>

#include <fmt/format.h>

#include "common/input_error.h"
#include "common/stage_log.h"
#include "geometry/swept_collision.h"
#include "graph/planner/general_cell_planner.h"

namespace feasiflow::graph {

namespace {

using Mask = std::uint64_t;
constexpr int kMaxParts = 58;  // the memo key holds the placed set and the first part (6 bits)

Mask bit(int i) { return Mask{1} << i; }
int popcount(Mask m) { return static_cast<int>(std::bitset<64>(m).count()); }

// A grasp: two finger plates, boxes in the part frame.
struct Grasp {
  std::array<Eigen::AlignedBox3d, 2> fingers;
  std::string description;
};

// The grasps of a part with part-frame bounding box `box`: fingers across the shorter horizontal
// side (both sides when equal), at each configured offset along the other side and, with a grasp
// spacing, every spacing from the centre; positions where a finger would overhang are dropped.
std::vector<Grasp> grasps_of(const Eigen::AlignedBox3d& box, const RobotConfig& robot) {
  const Eigen::Vector3d size = box.sizes();
  std::vector<int> pinch_axes;
  if (size.x() <= size.y() + 1e-9) pinch_axes.push_back(0);
  if (size.y() <= size.x() + 1e-9) pinch_axes.push_back(1);
  std::vector<Grasp> grasps;
  const double top = box.max().z();
  for (int axis : pinch_axes) {
    const int along = 1 - axis;
    const double length = size[along];
    const double half_room = length / 2.0 - robot.finger_width_mm / 2.0 + 1e-9;  // farthest a finger's centre may go
    // (offset from the centre in mm, description)
    std::vector<std::pair<double, std::string>> positions;
    for (double offset : robot.grasp_offsets) {
      positions.emplace_back(offset * length, "at " + std::to_string(static_cast<int>(std::lround(offset * 100))) + "% of its length");
    }
    if (robot.grasp_spacing_mm > 0.0) {
      // At most 16 positions each way: the blocking tables grow with every grasp.
      for (int k = 1; k <= 16 && k * robot.grasp_spacing_mm <= half_room; ++k) {
        for (const double sign : {1.0, -1.0}) {
          const double mm = sign * k * robot.grasp_spacing_mm;
          const bool listed = std::any_of(positions.begin(), positions.end(), [&](const auto& q) { return std::abs(q.first - mm) < 1e-6; });
          if (!listed) positions.emplace_back(mm, "at " + std::to_string(static_cast<long>(std::lround(mm))) + " mm from its centre");
        }
      }
    }
    for (const auto& [offset_mm, where] : positions) {
      if (std::abs(offset_mm) > half_room) continue;
      const double centre = box.center()[along] + offset_mm;
      Grasp g;
      for (int side = 0; side < 2; ++side) {
        Eigen::Vector3d lo, hi;
        lo[along] = centre - robot.finger_width_mm / 2.0;
        hi[along] = centre + robot.finger_width_mm / 2.0;
        lo[axis] = side == 0 ? box.min()[axis] - robot.finger_thickness_mm : box.max()[axis];
        hi[axis] = side == 0 ? box.min()[axis] : box.max()[axis] + robot.finger_thickness_mm;
        lo.z() = top - robot.finger_depth_mm;
        hi.z() = top + robot.finger_height_mm;
        g.fingers[side] = Eigen::AlignedBox3d(lo, hi);
      }
      g.description = std::string("fingers on the part's ") + (axis == 0 ? "x" : "y") + " sides " + where;
      grasps.push_back(g);
    }
  }
  return grasps;
}

struct ApproachMotion {
  Approach approach;
  Eigen::Vector3d from_mm;  // world: the part starts at its final pose + from_mm and moves back
};

std::vector<ApproachMotion> approaches_of(const Eigen::Isometry3d& pose, const Eigen::AlignedBox3d& box,
                                          const RobotConfig& robot) {
  const int long_axis = box.sizes().x() >= box.sizes().y() ? 0 : 1;
  const Eigen::Vector3d axial = pose.linear().col(long_axis), lateral = pose.linear().col(1 - long_axis);
  const double l = robot.approach_length_mm;
  std::vector<ApproachMotion> out;
  for (const ApproachDirection direction : robot.approach_directions) {
    switch (direction) {
      case ApproachDirection::top:
        out.push_back({Approach::top, Eigen::Vector3d(0, 0, l)});
        break;
      case ApproachDirection::axial:
        out.push_back({Approach::plus_axial, l * axial});
        out.push_back({Approach::minus_axial, -l * axial});
        break;
      case ApproachDirection::lateral:
        out.push_back({Approach::plus_lateral, l * lateral});
        out.push_back({Approach::minus_lateral, -l * lateral});
        break;
    }
  }
  return out;
}

// Which placed parts are fastened: the first part (fixture) and the stable ones, then repeatedly
// brackets touching a fastened part, parts touching a fastened bracket, and parts touching enough
// fastened parts.
Mask fastened_parts(int first, Mask placed, Mask stable, const std::vector<Mask>& touching, Mask brackets,
                    int contacts_to_fasten) {
  Mask fastened = bit(first) | (placed & stable);
  for (bool changed = true; changed;) {
    changed = false;
    for (int p = 0; p < 64; ++p) {
      if (!(placed & bit(p)) || (fastened & bit(p))) continue;
      const Mask fixed_neighbours = touching[p] & fastened;
      const bool is_fastened = (brackets & bit(p)) ? fixed_neighbours != 0
                                                   : (fixed_neighbours & brackets) != 0 ||
                                                         popcount(fixed_neighbours) >= contacts_to_fasten;
      if (is_fastened) {
        fastened |= bit(p);
        changed = true;
      }
    }
  }
  return fastened;
}

std::vector<Mask> touching_parts(const geometry::AssemblyGeometry& g) {
  std::vector<Mask> touching(g.parts.size(), 0);
  for (const auto& c : g.contacts) {
    const int a = g.surface_part[c.surface_a], b = g.surface_part[c.surface_b];
    touching[a] |= bit(b);
    touching[b] |= bit(a);
  }
  return touching;
}

std::vector<std::string> names(const geometry::AssemblyGeometry& g, Mask m) {
  std::vector<std::string> out;
  for (std::size_t p = 0; p < g.parts.size(); ++p) {
    if (m & bit(static_cast<int>(p))) out.push_back(g.parts[p].id);
  }
  return out;
}

// Parts whose lowest point lies on the table (z = 0 within the tolerance), when the robot config
// lets the table hold parts.
Mask table_supported(const geometry::AssemblyGeometry& g, const RobotConfig& robot) {
  Mask stable = 0;
  if (!robot.table_holds_parts) return stable;
  for (std::size_t p = 0; p < g.parts.size(); ++p) {
    if (std::abs(g.parts[p].world_mesh.vertices_mm.col(2).minCoeff()) <= robot.touch_tolerance_mm) stable |= bit(static_cast<int>(p));
  }
  return stable;
}

// Parts that reach below the table (z = 0) by more than the tolerance: none can be placed.
Mask parts_below_table(const geometry::AssemblyGeometry& g, const RobotConfig& robot) {
  Mask below = 0;
  for (std::size_t p = 0; p < g.parts.size(); ++p) {
    if (g.parts[p].world_mesh.vertices_mm.col(2).minCoeff() < -robot.touch_tolerance_mm) below |= bit(static_cast<int>(p));
  }
  return below;
}

// Parts whose catalog type the robot config calls a bracket.
Mask bracket_parts(const geometry::AssemblyGeometry& g, const RobotConfig& robot) {
  Mask brackets = 0;
  for (std::size_t p = 0; p < g.parts.size(); ++p) {
    const auto& types = robot.bracket_types;
    if (std::find(types.begin(), types.end(), g.parts[p].type) != types.end()) brackets |= bit(static_cast<int>(p));
  }
  return brackets;
}

// Phase 1, computed once per assembly: what blocks what. For part p along its approach a, the
// parts its swept volume hits; for each grasp k the parts its fingers hit on the way, among those
// the part itself does not hit (every use of the fingers' masks is on an approach clear of the
// placed parts); and whether grasp k puts a finger below the table.
struct BlockingTables {
  std::vector<std::vector<ApproachMotion>> approaches;             // [p][a]
  std::vector<std::vector<Mask>> part_blockers;                    // [p][a]
  std::vector<std::vector<std::vector<Mask>>> finger_blockers;     // [p][a][k]
  std::vector<std::vector<bool>> grasp_hits_table;                 // [p][k]
};

struct BudgetExceeded {};

}  // namespace

std::string to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::feasible: return "feasible";
    case PlanStatus::infeasible: return "infeasible";
    case PlanStatus::unknown: break;
  }
  return "unknown";
}

std::string to_string(Approach approach) {
  switch (approach) {
    case Approach::top: return "top";
    case Approach::plus_axial: return "+axial";
    case Approach::minus_axial: return "-axial";
    case Approach::plus_lateral: return "+lateral";
    case Approach::minus_lateral: return "-lateral";
    case Approach::direction: return "direction";
    case Approach::fixture: break;
  }
  return "fixture";
}

namespace {

// Every constraint and its name, in the enum's order: the one table both directions read.
constexpr std::array<std::pair<Constraint, const char*>, 9> kConstraintNames{{
    {Constraint::below_table, "below_table"},
    {Constraint::no_grasp, "no_grasp"},
    {Constraint::not_connected, "not_connected"},
    {Constraint::part_collision, "part_collision"},
    {Constraint::gripper_collision, "gripper_collision"},
    {Constraint::finger_hits_table, "finger_hits_table"},
    {Constraint::holding_limit, "holding_limit"},
    {Constraint::unsupported, "unsupported"},
    {Constraint::unstable, "unstable"},
}};

constexpr bool names_every_constraint_in_order() {
  for (std::size_t i = 0; i < kConstraintNames.size(); ++i) {
    if (static_cast<std::size_t>(kConstraintNames[i].first) != i) return false;
  }
  return static_cast<std::size_t>(Constraint::unstable) + 1 == kConstraintNames.size();
}
// A constraint added to the enum and not here would drop out of every diagnosis by name.
static_assert(names_every_constraint_in_order(), "kConstraintNames must list every Constraint, in order");

}  // namespace

std::string to_string(Constraint constraint) { return kConstraintNames[static_cast<std::size_t>(constraint)].second; }

std::string approach_text(const PlanStep& step) {
  if (step.approach != Approach::direction) return to_string(step.approach);
  static const std::pair<Eigen::Vector3d, const char*> axes[] = {{{0, 0, 1}, "+z"},  {{0, 0, -1}, "-z"}, {{1, 0, 0}, "+x"},
                                                                 {{-1, 0, 0}, "-x"}, {{0, 1, 0}, "+y"},  {{0, -1, 0}, "-y"}};
  for (const auto& [axis, name] : axes) {
    if (axis.dot(step.from) > 0.99996) return std::string("from ") + name;
  }
  return fmt::format("from ({:.2f}, {:.2f}, {:.2f})", step.from.x(), step.from.y(), step.from.z());
}

std::optional<Constraint> constraint_from_string(const std::string& name) {
  for (const auto& [constraint, constraint_name] : kConstraintNames) {
    if (name == constraint_name) return constraint;
  }
  return std::nullopt;
}

struct AssemblyPlanner::Impl {
  // Collision models of one mesh (shared by every part that uses it).
  struct MeshModel {
    int solid = -1;
    Eigen::AlignedBox3d box;
    std::vector<Grasp> grasps;
    std::vector<std::array<int, 2>> finger_solids;
  };

  RobotConfig robot;
  geometry::SweptCollisionChecker checker;
  std::map<std::string, MeshModel> models;
  std::unique_ptr<GeneralCellPlanner> general;  // the general cell's search, when robot.cell is general

  explicit Impl(RobotConfig r) : robot(std::move(r)), checker(robot.touch_tolerance_mm) {
    if (robot.cell == CellKind::general) general = std::make_unique<GeneralCellPlanner>(robot);
  }

  const MeshModel& model(const geometry::PartGeometry& part) {
    auto it = models.find(part.mesh_key);
    if (it != models.end()) return it->second;
    MeshModel m;
    const geometry::TriangleMesh local = geometry::transformed(part.world_mesh, part.pose.inverse());
    m.solid = checker.add_solid(local);
    m.box = Eigen::AlignedBox3d(local.vertices_mm.colwise().minCoeff().transpose(),
                                local.vertices_mm.colwise().maxCoeff().transpose());
    m.grasps = grasps_of(m.box, robot);
    for (const Grasp& g : m.grasps) {
      m.finger_solids.push_back({checker.add_solid(geometry::box_mesh(g.fingers[0].min(), g.fingers[0].max())),
                                 checker.add_solid(geometry::box_mesh(g.fingers[1].min(), g.fingers[1].max()))});
    }
    return models.emplace(part.mesh_key, std::move(m)).first->second;
  }

  bool finger_hits_table(const geometry::PartGeometry& part, const Grasp& grasp) const {
    for (const auto& finger : grasp.fingers) {
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d p = part.pose * finger.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
        if (p.z() < -robot.touch_tolerance_mm / 2.0) return true;
      }
    }
    return false;
  }

  // The collision models of the design's parts; InputError for no parts or more than kMaxParts.
  std::vector<const MeshModel*> models_of(const geometry::AssemblyGeometry& g) {
    const int n = static_cast<int>(g.parts.size());
    if (n == 0) throw common::InputError(g.name, "parts", "assembly has no parts");
    if (n > kMaxParts) throw common::InputError(g.name, "parts", "the planner handles at most 58 parts");
    std::vector<const MeshModel*> out;
    for (const auto& part : g.parts) out.push_back(&model(part));
    return out;
  }

  BlockingTables blocking_tables(const geometry::AssemblyGeometry& g, const std::vector<const MeshModel*>& model);

  bool fingers_hit(const MeshModel& m, std::size_t grasp, const geometry::PartGeometry& part, const ApproachMotion& a,
                   const MeshModel& other_model, const geometry::PartGeometry& other) {
    for (int side = 0; side < 2; ++side) {
      if (checker.sweep_hits(m.finger_solids[grasp][side], part.pose, a.from_mm, other_model.solid, other.pose)) return true;
    }
    return false;
  }
};

AssemblyPlanner::AssemblyPlanner(RobotConfig robot) : impl_(std::make_unique<Impl>(std::move(robot))) {}
AssemblyPlanner::~AssemblyPlanner() = default;
const RobotConfig& AssemblyPlanner::robot() const { return impl_->robot; }

BlockingTables AssemblyPlanner::Impl::blocking_tables(const geometry::AssemblyGeometry& g, const std::vector<const MeshModel*>& model) {
  const int n = static_cast<int>(g.parts.size());
  BlockingTables t;
  t.approaches.resize(n);
  t.part_blockers.resize(n);
  t.finger_blockers.resize(n);
  t.grasp_hits_table.resize(n);
  for (int p = 0; p < n; ++p) {
    const auto& part = g.parts[p];
    t.approaches[p] = approaches_of(part.pose, model[p]->box, robot);
    for (const Grasp& grasp : model[p]->grasps) t.grasp_hits_table[p].push_back(finger_hits_table(part, grasp));
    for (const ApproachMotion& a : t.approaches[p]) {
      Mask blockers = 0;
      std::vector<Mask> fingers(model[p]->grasps.size(), 0);
      for (int q = 0; q < n; ++q) {
        if (q == p) continue;
        if (checker.sweep_hits(model[p]->solid, part.pose, a.from_mm, model[q]->solid, g.parts[q].pose)) {
          blockers |= bit(q);
          continue;  // with q placed this approach is closed, whatever the fingers do
        }
        for (std::size_t k = 0; k < fingers.size(); ++k) {
          if (fingers_hit(*model[p], k, part, a, *model[q], g.parts[q])) fingers[k] |= bit(q);
        }
      }
      t.part_blockers[p].push_back(blockers);
      t.finger_blockers[p].push_back(fingers);
    }
  }
  return t;
}

namespace {

// The rules of adding a part to a partial assembly (first part, placed set), on the tables.
class AdditionRules {
 public:
  AdditionRules(const geometry::AssemblyGeometry& g, const BlockingTables& tables, const RobotConfig& robot)
      : tables_(tables),
        robot_(robot),
        touching_(touching_parts(g)),
        stable_(table_supported(g, robot)),
        below_table_(parts_below_table(g, robot)),
        brackets_(bracket_parts(g, robot)) {}

  const std::vector<Mask>& touching() const { return touching_; }
  bool below_table(int p) const { return (below_table_ & bit(p)) != 0; }

  // The first (approach, grasp) that brings p into the placed set, or (-1, -1).
  std::pair<int, int> way_in(int p, Mask placed) const {
    for (std::size_t a = 0; a < tables_.approaches[p].size(); ++a) {
      if (tables_.part_blockers[p][a] & placed) continue;
      for (std::size_t k = 0; k < tables_.finger_blockers[p][a].size(); ++k) {
        if (!(tables_.finger_blockers[p][a][k] & placed) && !tables_.grasp_hits_table[p][k]) {
          return {static_cast<int>(a), static_cast<int>(k)};
        }
      }
    }
    return {-1, -1};
  }
  Mask unfastened(int first, Mask placed) const {
    return placed & ~fastened_parts(first, placed, stable_, touching_, brackets_, robot_.contacts_to_fasten);
  }
  bool addable(int first, Mask placed, int p) const {
    if (below_table(p)) return false;
    if (placed != 0 && !(touching_[p] & placed)) return false;
    if (way_in(p, placed).first < 0) return false;
    return popcount(unfastened(first, placed | bit(p))) <= robot_.holding_limit;
  }

 private:
  const BlockingTables& tables_;
  const RobotConfig& robot_;
  std::vector<Mask> touching_;
  Mask stable_, below_table_, brackets_;
};

// Phase 2: can the partial assembly (first, placed) be completed? Depth first over every order,
// memoised on the state; throws BudgetExceeded after state_budget states.
class CompletionSearch {
 public:
  CompletionSearch(int n, const AdditionRules& rules, long state_budget, long& states_visited)
      : n_(n), all_(n == 64 ? ~Mask{0} : bit(n) - 1), rules_(rules), budget_(state_budget), visited_(states_visited) {}

  bool completes(int first, Mask placed) {
    if (placed == all_) return true;
    const Mask key = placed | (static_cast<Mask>(first) << n_);  // the first part's index in the top bits
    if (auto it = memo_.find(key); it != memo_.end()) return it->second;
    if (visited_ >= budget_) throw BudgetExceeded{};  // the budget's states searched, never one more
    ++visited_;
    bool ok = false;
    for (int p = 0; p < n_ && !ok; ++p) {
      if (!(placed & bit(p)) && rules_.addable(first, placed, p)) ok = completes(first, placed | bit(p));
    }
    memo_[key] = ok;
    return ok;
  }
  // Can part `first` start a complete sequence?
  bool starts_a_sequence(int first) { return rules_.addable(first, 0, first) && completes(first, bit(first)); }
  Mask all() const { return all_; }

 private:
  int n_;
  Mask all_;
  const AdditionRules& rules_;
  long budget_;
  long& visited_;
  std::unordered_map<Mask, bool> memo_;
};

// Phase 3 (feasible): every complete sequence, in part order, up to max_sequences, each with how
// its parts go in.
void list_sequences(const geometry::AssemblyGeometry& g, const BlockingTables& tables, const std::vector<const std::vector<Grasp>*>& grasps,
                    const AdditionRules& rules, CompletionSearch& search, long max_sequences, PlanResult& result) {
  const int n = static_cast<int>(g.parts.size());
  auto step_of = [&](int p, Mask placed) {
    const auto [a, k] = rules.way_in(p, placed);
    PlanStep step;
    step.part = g.parts[p].id;
    step.approach = tables.approaches[p][a].approach;
    step.grasp = k;
    step.grasp_description = (*grasps[p])[k].description;
    return step;
  };
  std::vector<std::string> sequence;
  std::vector<PlanStep> steps;
  std::function<void(int, Mask)> enumerate = [&](int first, Mask placed) {
    if (placed == search.all()) {
      if (static_cast<long>(result.sequences.size()) >= max_sequences) {
        result.sequences_truncated = true;
        return;
      }
      result.sequences.push_back(sequence);
      result.steps.push_back(steps);
      return;
    }
    for (int p = 0; p < n && !result.sequences_truncated; ++p) {
      if ((placed & bit(p)) || !rules.addable(first, placed, p) || !search.completes(first, placed | bit(p))) continue;
      sequence.push_back(g.parts[p].id);
      steps.push_back(step_of(p, placed));
      enumerate(first, placed | bit(p));
      sequence.pop_back();
      steps.pop_back();
    }
  };
  for (int first = 0; first < n && !result.sequences_truncated; ++first) {
    if (!search.starts_a_sequence(first)) continue;
    sequence = {g.parts[first].id};
    steps = {step_of(first, 0)};
    enumerate(first, bit(first));
  }
}

// Why part p cannot follow the placed parts.
BlockedPart blocked_part(const geometry::AssemblyGeometry& g, const BlockingTables& tables, const AdditionRules& rules, int first,
                         Mask placed, int p) {
  BlockedPart b{g.parts[p].id, Constraint::below_table, {}};
  if (rules.below_table(p)) return b;
  b.constraint = Constraint::no_grasp;
  if (tables.grasp_hits_table[p].empty()) return b;
  b.constraint = Constraint::not_connected;
  if (placed != 0 && !(rules.touching()[p] & placed)) return b;
  if (rules.way_in(p, placed).first >= 0) {
    b.constraint = Constraint::holding_limit;
    b.parts = names(g, rules.unfastened(first, placed | bit(p)));
    return b;
  }
  Mask part_hits = 0, finger_hits = 0;
  bool any_clear_approach = false;
  for (std::size_t a = 0; a < tables.approaches[p].size(); ++a) {
    if (tables.part_blockers[p][a] & placed) {
      part_hits |= tables.part_blockers[p][a] & placed;
      continue;
    }
    any_clear_approach = true;
    for (std::size_t k = 0; k < tables.finger_blockers[p][a].size(); ++k) finger_hits |= tables.finger_blockers[p][a][k] & placed;
  }
  b.constraint = !any_clear_approach ? Constraint::part_collision
                 : finger_hits != 0  ? Constraint::gripper_collision
                                     : Constraint::finger_hits_table;
  b.parts = names(g, any_clear_approach ? finger_hits : part_hits);
  return b;
}

// Phase 3 (infeasible or unknown): the deepest reachable partial assemblies (breadth first,
// within the budget), a sequence reaching each, and why each remaining part cannot follow.
void find_blocking_reasons(const geometry::AssemblyGeometry& g, const BlockingTables& tables, const AdditionRules& rules,
                           long state_budget, PlanResult& result) {
  const int n = static_cast<int>(g.parts.size());
  struct State {
    int first;
    Mask placed;
  };
  std::map<std::pair<int, Mask>, std::pair<int, Mask>> parent;  // state → previous state
  std::deque<State> queue;
  std::vector<State> deepest;
  int depth = 0;
  for (int first = 0; first < n; ++first) {
    if (!rules.addable(first, 0, first)) continue;
    parent[{first, bit(first)}] = {first, 0};
    queue.push_back({first, bit(first)});
  }
  long explored = 0;
  while (!queue.empty() && explored++ < state_budget) {
    const State s = queue.front();
    queue.pop_front();
    if (popcount(s.placed) > depth) {
      depth = popcount(s.placed);
      deepest.clear();
    }
    if (popcount(s.placed) == depth && deepest.size() < 8) deepest.push_back(s);
    for (int p = 0; p < n; ++p) {
      if ((s.placed & bit(p)) || !rules.addable(s.first, s.placed, p)) continue;
      const auto next = std::make_pair(s.first, s.placed | bit(p));
      if (parent.emplace(next, std::make_pair(s.first, s.placed)).second) queue.push_back({s.first, next.second});
    }
  }
  // No part can go first: the reason of each, as the first part on the empty table.
  if (deepest.empty()) {
    result.deepest_partial.emplace_back();
    std::vector<BlockedPart> blocked;
    for (int p = 0; p < n; ++p) blocked.push_back(blocked_part(g, tables, rules, p, 0, p));
    result.reasons.push_back(blocked);
  }
  for (const State& s : deepest) {
    std::vector<std::string> sequence;
    for (std::pair<int, Mask> at{s.first, s.placed}; at.second != 0; at = parent.at(at)) {
      const Mask added = at.second & ~parent.at(at).second;
      sequence.insert(sequence.begin(), g.parts[static_cast<std::size_t>(__builtin_ctzll(added))].id);
    }
    result.deepest_partial.push_back(sequence);
    std::vector<BlockedPart> blocked;
    for (int p = 0; p < n; ++p) {
      if (!(s.placed & bit(p))) blocked.push_back(blocked_part(g, tables, rules, s.first, s.placed, p));
    }
    result.reasons.push_back(blocked);
  }
}

BlockingCounts count_blocking(const BlockingTables& t) {
  BlockingCounts c;
  for (std::size_t p = 0; p < t.approaches.size(); ++p) {
    bool way_in = false;
    for (std::size_t a = 0; a < t.approaches[p].size(); ++a) {
      ++c.approaches;
      if (t.part_blockers[p][a] != 0) {
        ++c.blocked_approaches;
        continue;
      }
      for (std::size_t k = 0; k < t.finger_blockers[p][a].size(); ++k) {
        ++c.grasps;
        const bool blocked = t.finger_blockers[p][a][k] != 0 || t.grasp_hits_table[p][k];
        c.blocked_grasps += blocked ? 1 : 0;
        way_in = way_in || !blocked;
      }
    }
    c.parts_that_cannot_go_last += way_in ? 0 : 1;
  }
  return c;
}

}  // namespace

PlanResult AssemblyPlanner::plan(const geometry::AssemblyGeometry& g, PlanDetail detail) {
  if (impl_->general) return impl_->general->plan(g, detail);
  common::StageLog stage(g.name + ": plan", common::StageLog::kPerDesignMinimumMs);
  const int n = static_cast<int>(g.parts.size());
  const RobotConfig& robot = impl_->robot;
  const std::vector<const Impl::MeshModel*> model = impl_->models_of(g);
  std::vector<const std::vector<Grasp>*> grasps(n);
  for (int p = 0; p < n; ++p) grasps[p] = &model[p]->grasps;
  const BlockingTables tables = impl_->blocking_tables(g, model);
  const AdditionRules rules(g, tables, robot);

  PlanResult result;
  result.blocking = count_blocking(tables);
  CompletionSearch search(n, rules, robot.state_budget, result.states_visited);
  try {
    bool feasible = false;
    for (int first = 0; first < n; ++first) {
      if (search.starts_a_sequence(first)) feasible = true;
    }
    result.status = feasible ? PlanStatus::feasible : PlanStatus::infeasible;
  } catch (const BudgetExceeded&) {
    result.status = PlanStatus::unknown;
  }
  if (detail == PlanDetail::full && result.status == PlanStatus::feasible) {
    // The verdict stands; a budget spent while listing only cuts the list short.
    try {
      list_sequences(g, tables, grasps, rules, search, robot.max_sequences, result);
    } catch (const BudgetExceeded&) {
      result.sequences_truncated = true;
    }
  } else if (detail == PlanDetail::full) {
    find_blocking_reasons(g, tables, rules, robot.state_budget, result);
  }
  stage.set_result(std::string(to_string(result.status)) + ", " + std::to_string(result.states_visited) + " states searched");
  return result;
}

BlockingCounts AssemblyPlanner::blocking_counts(const geometry::AssemblyGeometry& g) {
  if (impl_->general) return impl_->general->blocking_counts(g);
  return count_blocking(impl_->blocking_tables(g, impl_->models_of(g)));
}

std::optional<std::string> AssemblyPlanner::check_sequence(const geometry::AssemblyGeometry& g,
                                                           const std::vector<PlanStep>& steps) {
  if (impl_->general) return impl_->general->check_sequence(g, steps);
  const RobotConfig& robot = impl_->robot;
  const int n = static_cast<int>(g.parts.size());
  if (static_cast<int>(steps.size()) != n) return "the sequence does not place every part";
  std::vector<int> index;
  for (const PlanStep& step : steps) {
    const auto it = std::find_if(g.parts.begin(), g.parts.end(), [&](const auto& p) { return p.id == step.part; });
    if (it == g.parts.end()) return "unknown part " + step.part;
    index.push_back(static_cast<int>(it - g.parts.begin()));
  }
  // A checker of its own: nothing from plan()'s tables or caches is used.
  geometry::SweptCollisionChecker checker(robot.touch_tolerance_mm);
  std::vector<int> solid(n);
  std::vector<Eigen::AlignedBox3d> box(n);
  for (int p = 0; p < n; ++p) {
    const geometry::TriangleMesh local = geometry::transformed(g.parts[p].world_mesh, g.parts[p].pose.inverse());
    solid[p] = checker.add_solid(local);
    box[p] = Eigen::AlignedBox3d(local.vertices_mm.colwise().minCoeff().transpose(), local.vertices_mm.colwise().maxCoeff().transpose());
  }
  const std::vector<Mask> touching = touching_parts(g);
  const Mask stable = table_supported(g, robot);
  const Mask brackets = bracket_parts(g, robot);
  Mask placed = 0;
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const int p = index[s];
    const auto& part = g.parts[p];
    const std::string at = "step " + std::to_string(s + 1) + " (" + part.id + "): ";
    if (placed & bit(p)) return at + "placed twice";
    if (placed != 0 && !(touching[p] & placed)) return at + "touches no placed part";
    const auto approaches = approaches_of(part.pose, box[p], robot);
    const auto approach =
        std::find_if(approaches.begin(), approaches.end(), [&](const ApproachMotion& a) { return a.approach == steps[s].approach; });
    if (approach == approaches.end()) return at + "approach " + to_string(steps[s].approach) + " is not allowed";
    const auto grasps = grasps_of(box[p], robot);
    if (steps[s].grasp < 0 || steps[s].grasp >= static_cast<int>(grasps.size())) return at + "no such grasp";
    const Grasp& grasp = grasps[static_cast<std::size_t>(steps[s].grasp)];
    if (impl_->finger_hits_table(part, grasp)) return at + "a finger goes below the table";
    const std::array<int, 2> fingers{checker.add_solid(geometry::box_mesh(grasp.fingers[0].min(), grasp.fingers[0].max())),
                                     checker.add_solid(geometry::box_mesh(grasp.fingers[1].min(), grasp.fingers[1].max()))};
    for (int q = 0; q < n; ++q) {
      if (!(placed & bit(q))) continue;
      if (checker.sweep_hits(solid[p], part.pose, approach->from_mm, solid[q], g.parts[q].pose)) return at + "the part hits " + g.parts[q].id;
      for (int f : fingers) {
        if (checker.sweep_hits(f, part.pose, approach->from_mm, solid[q], g.parts[q].pose)) return at + "a finger hits " + g.parts[q].id;
      }
    }
    placed |= bit(p);
    const Mask loose = placed & ~fastened_parts(index[0], placed, stable, touching, brackets, robot.contacts_to_fasten);
    if (popcount(loose) > robot.holding_limit) return at + std::to_string(popcount(loose)) + " parts unfastened";
  }
  return std::nullopt;
}

nlohmann::json plan_to_json(const PlanResult& r) {
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& sequence : r.steps) {
    nlohmann::json s = nlohmann::json::array();
    for (const PlanStep& step : sequence) {
      nlohmann::json j = {{"part", step.part}, {"approach", to_string(step.approach)}, {"grasp", step.grasp}, {"grasp_description", step.grasp_description}};
      if (step.approach == Approach::direction || step.approach == Approach::fixture) {
        j["from"] = {step.from.x(), step.from.y(), step.from.z()};
        j["held"] = step.held;
      }
      s.push_back(j);
    }
    steps.push_back(s);
  }
  nlohmann::json blocked = nlohmann::json::array();
  for (const auto& list : r.reasons) {
    nlohmann::json l = nlohmann::json::array();
    for (const BlockedPart& b : list) l.push_back({{"part", b.part}, {"constraint", to_string(b.constraint)}, {"parts", b.parts}});
    blocked.push_back(l);
  }
  return {{"status", to_string(r.status)},
          {"feasible", r.status == PlanStatus::unknown ? nlohmann::json() : nlohmann::json(r.status == PlanStatus::feasible)},
          {"sequences", r.sequences},
          {"sequences_truncated", r.sequences_truncated},
          {"steps", steps},
          {"reasons", {{"deepest_partial", r.deepest_partial}, {"blocked", blocked}}},
          {"states_visited", r.states_visited}};
}

}  // namespace feasiflow::graph
