#include "analysis/counterfactual.h"

#include <algorithm>
#include <chrono>
#include <cmath>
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

// Each part's translation in the table plane (mm): identifies a design reached by moves.
std::vector<Eigen::Vector2d> translations(const geometry::Assembly& design) {
  std::vector<Eigen::Vector2d> t;
  // Rounded to µm, so that a step there and back compares equal.
  const auto um = [](double mm) { return std::round(mm * 1e3) / 1e3; };
  for (const auto& p : design.parts) t.emplace_back(um(p.pose.translation().x()), um(p.pose.translation().y()));
  return t;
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
  // Designs already visited (translations of every part), so that a step back is never taken.
  std::vector<std::vector<Eigen::Vector2d>> visited{translations(current.design)};
  // Unless the planner accepts a design on the way, the result is the one of highest log q (the
  // search may pass through lower ones); moves beyond it are dropped.
  Evaluated best = current;
  std::size_t best_moves = 0;
  // A design the planner already accepts (the flow's false alarm) needs no change at all.
  run_planner(c, current, options.robot);
  std::string best_status = c.planner_status;
  for (int move = 0; move < options.max_moves && !c.verified && c.planner_runs < options.max_planner_runs; ++move) {
    const GradientMap map = gradient_map(model, current.design, cache);
    // The best by the flow's actual log q of the few unvisited candidates (each part along each
    // axis by ± step) that the gradient predicts to gain most; none when no candidate is valid.
    struct Step {
      Evaluated design;
      PartMove move;
      bool found = false;
    };
    const auto best_step = [&](double step_mm) {
      struct Candidate {
        int part;
        Eigen::Vector2d t;
        double predicted;
      };
      std::vector<Candidate> candidates;
      if (c.total_mm + step_mm > options.max_total_mm + 1e-9) return Step{};
      for (const auto& p : map.parts) {
        for (int axis = 0; axis < 2; ++axis) {
          for (const double sign : {1.0, -1.0}) {
            Eigen::Vector2d t = Eigen::Vector2d::Zero();
            t(axis) = sign * step_mm;
            candidates.push_back({p.part, t, p.log_q_per_mm.dot(t)});
          }
        }
      }
      std::stable_sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) { return a.predicted > b.predicted; });
      Step best;
      int tried = 0;
      for (const Candidate& cand : candidates) {
        if (tried == options.candidates) break;
        geometry::Assembly next = moved(current.design, cand.part, cand.t);
        if (std::find(visited.begin(), visited.end(), translations(next)) != visited.end()) continue;
        ++tried;
        Evaluated e = evaluate(model, std::move(next), cache, tolerance, current.components, c.designs_scored);
        if (e.valid && (!best.found || e.log_q > best.design.log_q)) {
          best.design = std::move(e);
          best.move = {current.design.parts[static_cast<std::size_t>(cand.part)].id, cand.t};
          best.found = true;
        }
      }
      return best;
    };
    // A coarse step that raises log q, else a fine one that does; at a local maximum the best
    // coarse step all the same, so the search spends its budget rather than stopping early.
    Step step = best_step(options.grid_mm);
    if (!step.found || step.design.log_q <= current.log_q) {
      Step fine = best_step(options.fine_mm);
      if (fine.found && (fine.design.log_q > current.log_q || !step.found)) step = std::move(fine);
    }
    if (!step.found) break;
    c.moves.push_back(step.move);
    c.total_mm += step.move.translation_mm.norm();
    current = std::move(step.design);
    visited.push_back(translations(current.design));
    if (current.log_q > best.log_q) {
      best = current;
      best_moves = c.moves.size();
    }
    // The planner judges every design the search moves to, as in the random baseline: log q
    // guides, only the planner verifies.
    run_planner(c, current, options.robot);
    if (best_moves == c.moves.size()) best_status = c.planner_status;
  }
  if (!c.verified && best_moves < c.moves.size()) {
    current = std::move(best);
    c.moves.resize(best_moves);
    c.total_mm = 0.0;
    for (const auto& m : c.moves) c.total_mm += m.translation_mm.norm();
    c.planner_status = best_status;  // the verdict on the design returned, not the last one seen
  }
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
  run_planner(c, current, options.robot);
  for (int attempt = 0; !c.verified && attempt < 4 * options.max_moves && static_cast<int>(c.moves.size()) < options.max_moves &&
                       c.planner_runs < options.max_planner_runs;
       ++attempt) {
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
