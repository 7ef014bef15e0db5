#include "analysis/counterfactual.h"

#include <algorithm>
#include <chrono>
#include <functional>
#include <numeric>
#include <random>

#include "analysis/gradient_map.h"
#include "geometry/swept_collision.h"
#include "graph/assembly_planner.h"
#include "graph/grace_features.h"

namespace feasiflow::analysis {

namespace {

using Clock = std::chrono::steady_clock;

// A candidate design: geometry, its log q, and whether its parts stay apart.
struct Evaluated {
  geometry::Assembly design;
  geometry::AssemblyGeometry geometry;
  double log_q = 0.0;
  int components = 0;
  bool valid = false;
};

// A candidate is valid when no parts interpenetrate and the parts fall into no more groups of
// touching parts than max_components (a move may not break the structure apart).
Evaluated evaluate(const FeasibilityModel& model, geometry::Assembly design, geometry::SegmentedMeshCache& cache, double tolerance,
                   int max_components, int& scored) {
  Evaluated e;
  e.geometry = geometry::derive_assembly_geometry(design, {}, &cache);
  e.design = std::move(design);
  e.components = contact_components(e.geometry);
  e.valid = e.components <= max_components && !parts_interpenetrate(e.geometry, tolerance);
  if (e.valid) {
    e.log_q = model.score({graph::make_grace_graph(graph::build_assembly_graph(e.geometry))}, {e.design.name})[0].log_q;
    ++scored;
  }
  return e;
}

void run_planner(Counterfactual& c, const Evaluated& e, const graph::RobotConfig& robot) {
  graph::AssemblyPlanner planner(robot);
  const graph::PlanResult plan = planner.plan(e.geometry);
  ++c.planner_runs;
  c.planner_status = graph::to_string(plan.status);
  c.verified = plan.status == graph::PlanStatus::feasible;
}

Counterfactual start(const std::string& method, const FeasibilityModel& model, const geometry::Assembly& assembly,
                     geometry::SegmentedMeshCache& cache, Evaluated& current, const CounterfactualOptions& options) {
  Counterfactual c;
  c.method = method;
  c.delta = model.delta;
  c.planner_status = "not run";
  current = evaluate(model, assembly, cache, options.robot.touch_tolerance_mm, static_cast<int>(assembly.parts.size()), c.designs_scored);
  c.log_q_before = c.log_q_after = current.log_q;
  return c;
}

void finish(Counterfactual& c, const Evaluated& current, Clock::time_point began) {
  c.log_q_after = current.log_q;
  c.reached_delta = current.log_q >= c.delta;
  c.design = current.design;
  c.design.name += "-counterfactual";
  c.design.label.reset();
  c.seconds = std::chrono::duration<double>(Clock::now() - began).count();
}

}  // namespace

int contact_components(const geometry::AssemblyGeometry& geometry) {
  std::vector<int> parent(geometry.parts.size());
  std::iota(parent.begin(), parent.end(), 0);
  const std::function<int(int)> root = [&](int i) { return parent[i] == i ? i : parent[i] = root(parent[i]); };
  for (const auto& contact : geometry.contacts) {
    parent[root(geometry.surface_part[contact.surface_a])] = root(geometry.surface_part[contact.surface_b]);
  }
  int components = 0;
  for (std::size_t i = 0; i < parent.size(); ++i) components += root(static_cast<int>(i)) == static_cast<int>(i);
  return components;
}

bool parts_interpenetrate(const geometry::AssemblyGeometry& geometry, double tolerance_mm) {
  geometry::SweptCollisionChecker checker(tolerance_mm);
  std::vector<int> solids;
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  for (const auto& p : geometry.parts) solids.push_back(checker.add_solid(p.world_mesh));
  for (std::size_t a = 0; a < solids.size(); ++a) {
    for (std::size_t b = a + 1; b < solids.size(); ++b) {
      if (!checker.swept_bounds(solids[a], identity, Eigen::Vector3d::Zero())
               .intersects(checker.swept_bounds(solids[b], identity, Eigen::Vector3d::Zero()))) {
        continue;
      }
      if (checker.sweep_hits(solids[a], identity, Eigen::Vector3d::Zero(), solids[b], identity)) return true;
    }
  }
  return false;
}

Counterfactual search_counterfactual(const FeasibilityModel& model, const geometry::Assembly& assembly,
                                     geometry::SegmentedMeshCache& cache, const CounterfactualOptions& options) {
  const auto began = Clock::now();
  Evaluated current;
  Counterfactual c = start("gradient", model, assembly, cache, current, options);
  const double tolerance = options.robot.touch_tolerance_mm;
  bool planned_current = false;  // the planner has judged the current design
  for (int move = 0; move < options.max_moves; ++move) {
    if (current.log_q >= model.delta) {
      run_planner(c, current, options.robot);
      planned_current = true;
      if (c.verified) break;
    }
    const GradientMap map = gradient_map(model, current.design, cache);
    // Candidates: each part along each axis by ± one step; ranked by the gain the gradient predicts.
    bool accepted = false;
    for (const double step : {options.grid_mm, options.fine_mm}) {
      struct Candidate {
        int part;
        Eigen::Vector2d t;
        double predicted;
      };
      std::vector<Candidate> candidates;
      for (const auto& p : map.parts) {
        for (int axis = 0; axis < 2; ++axis) {
          for (const double sign : {1.0, -1.0}) {
            Eigen::Vector2d t = Eigen::Vector2d::Zero();
            t(axis) = sign * step;
            if (c.total_mm + step > options.max_total_mm + 1e-9) continue;
            candidates.push_back({p.part, t, p.log_q_per_mm.dot(t)});
          }
        }
      }
      std::stable_sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) { return a.predicted > b.predicted; });
      candidates.resize(std::min<std::size_t>(candidates.size(), static_cast<std::size_t>(options.candidates)));
      Evaluated best;
      const Candidate* chosen = nullptr;
      for (const Candidate& cand : candidates) {
        Evaluated e = evaluate(model, moved(current.design, cand.part, cand.t), cache, tolerance, current.components, c.designs_scored);
        if (e.valid && e.log_q > current.log_q && (!chosen || e.log_q > best.log_q)) {
          best = std::move(e);
          chosen = &cand;
        }
      }
      if (chosen) {
        c.moves.push_back({current.design.parts[static_cast<std::size_t>(chosen->part)].id, chosen->t});
        c.total_mm += chosen->t.norm();
        current = std::move(best);
        accepted = true;
        planned_current = false;
        break;
      }
    }
    if (!accepted) break;
  }
  if (!c.verified && !planned_current && current.log_q >= model.delta) run_planner(c, current, options.robot);
  finish(c, current, began);
  return c;
}

Counterfactual random_counterfactual(const FeasibilityModel& model, const geometry::Assembly& assembly,
                                     geometry::SegmentedMeshCache& cache, const CounterfactualOptions& options) {
  const auto began = Clock::now();
  Evaluated current;
  Counterfactual c = start("random", model, assembly, cache, current, options);
  std::mt19937_64 rng(options.seed);
  std::uniform_int_distribution<int> part(0, static_cast<int>(assembly.parts.size()) - 1), direction(0, 3);
  for (int attempt = 0; attempt < 4 * options.max_moves && static_cast<int>(c.moves.size()) < options.max_moves; ++attempt) {
    if (c.total_mm + options.grid_mm > options.max_total_mm + 1e-9) break;
    Eigen::Vector2d t = Eigen::Vector2d::Zero();
    const int d = direction(rng);
    t(d / 2) = (d % 2 ? -1.0 : 1.0) * options.grid_mm;
    const int p = part(rng);
    Evaluated e = evaluate(model, moved(current.design, p, t), cache, options.robot.touch_tolerance_mm, current.components, c.designs_scored);
    if (!e.valid) continue;
    c.moves.push_back({current.design.parts[static_cast<std::size_t>(p)].id, t});
    c.total_mm += t.norm();
    current = std::move(e);
    run_planner(c, current, options.robot);
    if (c.verified) break;
  }
  finish(c, current, began);
  return c;
}

nlohmann::json to_json(const Counterfactual& c) {
  nlohmann::json moves = nlohmann::json::array();
  for (const auto& m : c.moves) moves.push_back({{"part", m.part}, {"translation_mm", {m.translation_mm.x(), m.translation_mm.y()}}});
  return {{"method", c.method},         {"reached_delta", c.reached_delta}, {"verified", c.verified},
          {"planner", c.planner_status}, {"moves", moves},                  {"total_mm", c.total_mm},
          {"log_q_before", c.log_q_before}, {"log_q_after", c.log_q_after}, {"delta", c.delta},
          {"designs_scored", c.designs_scored}, {"planner_runs", c.planner_runs}, {"seconds", c.seconds}};
}

}  // namespace feasiflow::analysis
