#include "analysis/explanations/counterfactual.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <numeric>
#include <optional>
#include <random>

#include "analysis/explanations/gradient_map.h"
#include "geometry/assembly_checks.h"
#include "graph/grace_features.h"
#include "graph/planner/assembly_planner.h"

namespace feasiflow::analysis {

namespace {

using Clock = std::chrono::steady_clock;

// A candidate design: geometry, the model's score of it, and whether its parts stay apart.
struct Evaluated {
  geometry::Assembly design;
  geometry::AssemblyGeometry geometry;
  double score = 0.0;
  int components = 0;
  bool valid = false;
};

// With `from` and moved_part, design is `from`'s with that part moved: only its distances are
// measured again.
Evaluated evaluate(const FeasibilityScorer& model, geometry::Assembly design, geometry::SegmentedMeshCache& cache,
                   geometry::InterpenetrationChecker& overlaps, int max_components, int& scored, const Evaluated* from = nullptr,
                   int moved_part = -1) {
  Evaluated e;
  e.geometry = from != nullptr ? geometry::derive_moved_geometry(design, moved_part, from->geometry, cache)
                               : geometry::derive_assembly_geometry(design, cache);
  e.design = std::move(design);
  e.components = geometry::contact_components(e.geometry);
  const std::optional<double> score = candidate_score(model, e.geometry, max_components, overlaps);
  e.valid = score.has_value();
  if (e.valid) {
    e.score = *score;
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
  c.planner_status = plan.status;
  c.verified = plan.status == graph::PlanStatus::feasible;
}

// A design of a walk, with the moves that lead to it from the given one.
struct Reached {
  Evaluated design;
  std::vector<PartMove> moves;
  double total_mm = 0.0;
};

// The walk of one search from the given design (its first entry), spending the budget of moves and
// displacement; it counts the designs it scores.
using WalkFrom = std::function<std::vector<Reached>(const Evaluated& given, int& designs_scored)>;

enum class JudgingOrder {
  highest_score,  // the planner judges the moved designs from the highest score down; without a
                  // verified one, the design of highest score (the given one included) is returned
  farthest_first  // from the last design of the walk back; without a verified one, the last
};

// The planner's verdict may not need every move of the walk: drops, one at a time in order, each
// move without which the planner still accepts the design — a smaller change to make. Counts the
// designs scored and the planner runs it takes.
Reached without_unneeded_moves(const FeasibilityScorer& model, const geometry::Assembly& assembly, Reached accepted, int max_components,
                               geometry::SegmentedMeshCache& cache, geometry::InterpenetrationChecker& overlaps,
                               const CounterfactualOptions& options, Counterfactual& c) {
  for (std::size_t m = 0; m < accepted.moves.size();) {
    std::vector<PartMove> fewer = accepted.moves;
    fewer.erase(fewer.begin() + static_cast<std::ptrdiff_t>(m));
    geometry::Assembly design = assembly;
    double total_mm = 0.0;
    for (const PartMove& move : fewer) {
      const auto part = std::find_if(design.parts.begin(), design.parts.end(), [&](const auto& p) { return p.id == move.part; });
      design = geometry::moved(design, static_cast<int>(part - design.parts.begin()), move.translation_mm);
      total_mm += move.translation_mm.norm();
    }
    Evaluated e = evaluate(model, std::move(design), cache, overlaps, max_components, c.designs_scored);
    bool still_accepted = false;
    if (e.valid) {
      ++c.planner_runs_dropping;
      still_accepted = graph::AssemblyPlanner(options.robot).plan(e.geometry).status == graph::PlanStatus::feasible;
    }
    if (still_accepted) {
      accepted = {std::move(e), std::move(fewer), total_mm};
    } else {
      ++m;
    }
  }
  return accepted;
}

// What both searches share: the planner judges the design as given (a design it accepts, the
// flow's false alarm, needs no change), then — while runs are left — the walk's designs in the
// order given, stopping at the first it accepts; then the moves the accepted design does not need
// are dropped.
Counterfactual judge_walk(const std::string& method, const FeasibilityScorer& model, const geometry::Assembly& assembly,
                          geometry::SegmentedMeshCache& cache, geometry::InterpenetrationChecker& overlaps,
                          const CounterfactualOptions& options, const WalkFrom& walk_from, JudgingOrder judging) {
  const auto began = Clock::now();
  Counterfactual c;
  c.method = method;
  c.delta = model.threshold();
  std::vector<Reached> walk{{evaluate(model, assembly, cache, overlaps, static_cast<int>(assembly.parts.size()),
                                      c.designs_scored),
                             {},
                             0.0}};
  // The design as given must have a score: when the flow could not score it (it is no candidate,
  // yet its parts stay apart), FeasibilityModel::score throws, naming it.
  if (!walk.front().design.valid && !overlaps.parts_interpenetrate(walk.front().design.geometry)) {
    model.score({graph::make_grace_graph(graph::build_assembly_graph(walk.front().design.geometry))}, {assembly.name});
  }
  c.score_before = walk.front().design.score;
  run_planner(c, walk.front().design, options.robot);
  std::size_t result = 0;
  if (!c.verified && c.planner_runs < options.max_planner_runs) {
    walk = walk_from(walk.front().design, c.designs_scored);
    std::vector<std::size_t> order(walk.size() - 1);
    std::iota(order.begin(), order.end(), std::size_t{1});
    if (judging == JudgingOrder::highest_score) {
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return walk[a].design.score > walk[b].design.score; });
    } else {
      std::reverse(order.begin(), order.end());
    }
    // The design returned unless the planner accepts one, and its verdict.
    if (judging == JudgingOrder::farthest_first && !order.empty()) result = order.front();
    std::optional<graph::PlanStatus> result_status = result == 0 ? c.planner_status : std::nullopt;
    for (const std::size_t i : order) {
      if (c.planner_runs >= options.max_planner_runs) break;
      run_planner(c, walk[i].design, options.robot);
      const bool better = judging == JudgingOrder::highest_score ? walk[i].design.score > walk[result].design.score : i == result;
      if (c.verified || better) {
        result = i;
        result_status = c.planner_status;
      }
      if (c.verified) break;
    }
    c.planner_status = result_status;
  }
  Reached changed = walk[result];
  if (c.verified && options.drop_unneeded_moves) {
    changed = without_unneeded_moves(model, assembly, std::move(changed), walk.front().design.components, cache, overlaps, options, c);
  }
  c.moves = changed.moves;
  c.total_mm = changed.total_mm;
  c.score_after = changed.design.score;
  c.reached_delta = c.score_after >= c.delta;
  c.design = changed.design.design;
  c.design.name += "-counterfactual";
  c.design.label.reset();
  c.seconds = std::chrono::duration<double>(Clock::now() - began).count();
  return c;
}

}  // namespace

std::optional<double> candidate_score(const FeasibilityScorer& model, const geometry::AssemblyGeometry& geometry, int max_components,
                                      geometry::InterpenetrationChecker& overlaps) {
  if (geometry::contact_components(geometry) > max_components || overlaps.parts_interpenetrate(geometry)) return std::nullopt;
  // A flow of many layers can overflow far from its training data: a design it cannot score (log q
  // not finite, so no verdict) is no candidate.
  const FeasibilityScore s = model.score({graph::make_grace_graph(graph::build_assembly_graph(geometry))}, {""}, DomainCheck::off)[0];
  if (!s.out_of_domain.empty() || !std::isfinite(s.score)) return std::nullopt;
  return s.score;
}

Counterfactual search_counterfactual(const FeasibilityScorer& model, const geometry::Assembly& assembly,
                                     geometry::SegmentedMeshCache& cache, const CounterfactualOptions& options) {
  // One checker for the search: each mesh's collision model is built once, not per candidate.
  geometry::InterpenetrationChecker overlaps(options.robot.touch_tolerance_mm);
  const WalkFrom walk_from = [&](const Evaluated& given, int& designs_scored) {
    std::vector<Reached> walk{{given, {}, 0.0}};
    // Designs already visited (translations of every part), so that a step back is never taken.
    std::vector<std::vector<Eigen::Vector2d>> visited{translations(given.design)};
    for (int move = 0; move < options.max_moves; ++move) {
      const Reached& current = walk.back();
      const GradientMap map = gradient_map(model, current.design.design, cache);
      // The best by the model's actual score of the few unvisited candidates (each part along each
      // axis by ± step) that the gradient predicts to gain most; none when no candidate is valid.
      // Judging only the gradient's few keeps the walk off moves of high score that the gradient
      // does not foresee, which the planner accepts less often (docs/decisions/counterfactual-walk-variants.md).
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
        if (current.total_mm + step_mm > options.max_total_mm + 1e-9) return Step{};
        std::vector<Candidate> candidates;
        for (const auto& p : map.parts) {
          for (int axis = 0; axis < 2; ++axis) {
            for (const double sign : {1.0, -1.0}) {
              Eigen::Vector2d t = Eigen::Vector2d::Zero();
              t(axis) = sign * step_mm;
              candidates.push_back({p.part, t, p.score_per_mm.dot(t)});
            }
          }
        }
        std::stable_sort(candidates.begin(), candidates.end(),
                         [](const Candidate& a, const Candidate& b) { return a.predicted > b.predicted; });
        Step best;
        int tried = 0;
        for (const Candidate& cand : candidates) {
          if (tried == options.candidates) break;
          geometry::Assembly next = geometry::moved(current.design.design, cand.part, cand.t);
          if (std::find(visited.begin(), visited.end(), translations(next)) != visited.end()) continue;
          ++tried;
          Evaluated e = evaluate(model, std::move(next), cache, overlaps, current.design.components, designs_scored, &current.design, cand.part);
          if (e.valid && (!best.found || e.score > best.design.score)) {
            best.design = std::move(e);
            best.move = {current.design.design.parts[static_cast<std::size_t>(cand.part)].id, cand.t};
            best.found = true;
          }
        }
        return best;
      };
      // A coarse step that raises the score, else a fine one that does; at a local maximum the best
      // coarse step all the same, so the walk spends its budget rather than stopping early.
      Step step = best_step(options.grid_mm);
      if (!step.found || step.design.score <= current.design.score) {
        Step fine = best_step(options.fine_mm);
        if (fine.found && (fine.design.score > current.design.score || !step.found)) step = std::move(fine);
      }
      if (!step.found) break;
      Reached next{std::move(step.design), current.moves, current.total_mm + step.move.translation_mm.norm()};
      next.moves.push_back(step.move);
      visited.push_back(translations(next.design.design));
      walk.push_back(std::move(next));
    }
    return walk;
  };
  return judge_walk("gradient", model, assembly, cache, overlaps, options, walk_from, JudgingOrder::highest_score);
}

Counterfactual random_counterfactual(const FeasibilityScorer& model, const geometry::Assembly& assembly,
                                     geometry::SegmentedMeshCache& cache, const CounterfactualOptions& options) {
  // One checker for the search: each mesh's collision model is built once, not per candidate.
  geometry::InterpenetrationChecker overlaps(options.robot.touch_tolerance_mm);
  const WalkFrom walk_from = [&](const Evaluated& given, int& designs_scored) {
    std::mt19937_64 rng(options.seed);
    std::uniform_int_distribution<int> part(0, static_cast<int>(assembly.parts.size()) - 1), direction(0, 3);
    std::vector<Reached> walk{{given, {}, 0.0}};
    for (int attempt = 0; attempt < 4 * options.max_moves && static_cast<int>(walk.size()) <= options.max_moves &&
                          walk.back().total_mm + options.grid_mm <= options.max_total_mm + 1e-9;
         ++attempt) {
      const Reached& current = walk.back();
      Eigen::Vector2d t = Eigen::Vector2d::Zero();
      const int d = direction(rng);
      t(d / 2) = (d % 2 ? -1.0 : 1.0) * options.grid_mm;
      const int p = part(rng);
      Evaluated e = evaluate(model, geometry::moved(current.design.design, p, t), cache, overlaps, current.design.components, designs_scored,
                             &current.design, p);
      if (!e.valid) continue;
      Reached next{std::move(e), current.moves, current.total_mm + t.norm()};
      next.moves.push_back({current.design.design.parts[static_cast<std::size_t>(p)].id, t});
      walk.push_back(std::move(next));
    }
    return walk;
  };
  return judge_walk("random", model, assembly, cache, overlaps, options, walk_from, JudgingOrder::farthest_first);
}

std::string planner_status_name(const Counterfactual& c) {
  return c.planner_status ? graph::to_string(*c.planner_status) : "not run";
}

nlohmann::json to_json(const Counterfactual& c) {
  nlohmann::json moves = nlohmann::json::array();
  for (const auto& m : c.moves) moves.push_back({{"part", m.part}, {"translation_mm", {m.translation_mm.x(), m.translation_mm.y()}}});
  return {{"method", c.method},         {"reached_delta", c.reached_delta}, {"verified", c.verified},
          {"planner", planner_status_name(c)}, {"moves", moves},                  {"total_mm", c.total_mm},
          {"score_before", c.score_before}, {"score_after", c.score_after}, {"delta", c.delta},
          {"designs_scored", c.designs_scored}, {"planner_runs", c.planner_runs}, {"planner_runs_dropping", c.planner_runs_dropping}};
}

}  // namespace feasiflow::analysis
