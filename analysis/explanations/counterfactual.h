// Counterfactual search: for a design the model scores infeasible (score < δ; the score is log q
// or the model's near-miss ratio), a small change of part translations in the table plane that
// raises the score, guided by the gradient map; parts never
// interpenetrate and a move never splits the parts into more groups of touching parts than before.
// A counterfactual counts only when the planner, run on the re-derived geometry of the changed
// design, says it can be assembled. The planner first judges the design as given (a false alarm
// of the model needs no change); then the model alone walks through the budget of moves and
// displacement, and the planner judges the designs of the walk from the highest score down until
// it accepts one or its runs are spent — with a budget of two runs: search,
// then verify the result once. The random baseline walks by random moves of random parts through the
// same budget of moves and displacement, and the planner judges its designs from the farthest
// moved back, with the same budget of runs. Once the planner accepts a design, both drop, one at
// a time, the moves it accepts the design without (more planner runs, counted apart).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/model/feasibility_scorer.h"
#include "geometry/assembly.h"
#include "geometry/assembly_checks.h"
#include "geometry/assembly_geometry.h"
#include "graph/planner/assembly_planner.h"
#include "graph/planner/robot_config.h"

namespace feasiflow::analysis {

struct CounterfactualOptions {
  double grid_mm = 20.0;          // coarse steps, the generator's grid
  double fine_mm = 5.0;           // fine steps when no coarse step raises the score
  int max_moves = 8;              // moves of a walk
  double max_total_mm = 120.0;    // budget: total displacement of all moves
  int max_planner_runs = 7;       // budget: designs the planner judges, the given one included
  int candidates = 6;             // moves tried per step, the most promising by the gradient
  bool drop_unneeded_moves = true;  // once verified, drop the moves the planner's verdict does not need
  std::uint64_t seed = 1;         // random baseline
  graph::RobotConfig robot;
};

struct PartMove {
  std::string part;
  Eigen::Vector2d translation_mm = Eigen::Vector2d::Zero();
};

struct Counterfactual {
  std::string method;                 // "gradient" or "random"
  bool reached_delta = false;         // score ≥ δ at the end
  bool verified = false;              // the planner says the changed design is feasible
  std::optional<graph::PlanStatus> planner_status;  // the planner's verdict on the changed design; nothing: not run
  std::vector<PartMove> moves;        // the moves that make the changed design, in order
  double total_mm = 0.0;              // Σ |move|
  double score_before = 0.0, score_after = 0.0, delta = 0.0;
  int designs_scored = 0;
  int planner_runs = 0;               // the planner stops at the first design it accepts: a verified
                                      // counterfactual within a budget of B runs has planner_runs ≤ B
  int planner_runs_dropping = 0;      // further runs, after the verdict, to drop unneeded moves
  double seconds = 0.0;
  geometry::Assembly design;          // the changed design
};

Counterfactual search_counterfactual(const FeasibilityScorer& model, const geometry::Assembly& assembly,
                                     geometry::SegmentedMeshCache& cache, const CounterfactualOptions& options = {});

Counterfactual random_counterfactual(const FeasibilityScorer& model, const geometry::Assembly& assembly,
                                     geometry::SegmentedMeshCache& cache, const CounterfactualOptions& options = {});

// The model's score of a changed design, or nothing when the searches may not move to it: its parts
// interpenetrate, they fall into more than max_components groups of touching parts (a move may not
// break the structure apart), or the flow cannot score it (log q not finite: no verdict). overlaps holds the
// touching tolerance and keeps its collision models across the candidates of one search.
std::optional<double> candidate_score(const FeasibilityScorer& model, const geometry::AssemblyGeometry& geometry, int max_components,
                                      geometry::InterpenetrationChecker& overlaps);

// The planner's verdict as written in the JSON form: "feasible", "infeasible", "unknown", "not run".
std::string planner_status_name(const Counterfactual& c);

// Every field but the design and seconds: the JSON of one search is the same from run to run (and
// across the ranks of a report), so that outputs can be compared byte for byte.
nlohmann::json to_json(const Counterfactual& c);

}  // namespace feasiflow::analysis
