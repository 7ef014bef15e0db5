// Study: counterfactuals and diagnosis on the infeasible assemblies of a data set's split
// (test by default).
//  - the fraction for which a planner-verified counterfactual is found by the gradient search and
//    by the random baseline with the same budget (moves, total displacement, planner runs; its
//    rate is the mean over several seeds, one draw being noisy), the median total displacement of
//    the verified ones, and the time per assembly — for budgets of total displacement of 40, 60
//    and 120 mm (the default) or those given, each with two planner runs (the design as given,
//    then the search's result: search, then verify once) and with seven. One search with seven serves
//    both: the planner stops at the first design it accepts, in the same order whatever the budget
//    of runs, so a design verified within two runs has planner_runs ≤ 2;
//  - one move away: every valid 20 mm move of one part along x or y, scored by the flow and judged
//    by the planner — how often a single move makes the design buildable at all, how often a
//    random one does, and how often the move of highest score (or of highest predicted gain by the
//    gradient) does: the room the search has and how well the model's score ranks the moves;
//  - diagnosis: how often the part the gradient map blames most (analysis::diagnose: the steepest
//    translation gradient) is one the planner names in its blocking reasons (the blocked part or
//    the parts involved), against the rate of a part drawn at random and of the part of largest
//    feature sensitivity.
// Usage: study_counterfactuals [MODEL DATA [MAX_ASSEMBLIES [SPLIT [BUDGETS_MM]]]]   (default: samples/data/model on
// a data set of 200 + 100 designs generated here, at most 40 assemblies; the infeasible designs of
// the test split; budgets 40,60,120 — a comma-separated list, e.g. 40 alone for a quicker run on
// more designs)
#include <algorithm>
#include <array>
#include <cstdio>
#include <optional>
#include <sstream>
#include <string>

#include "analysis/explanations/counterfactual.h"
#include "analysis/explanations/diagnosis.h"
#include "analysis/explanations/gradient_map.h"
#include "analysis/model/feasibility_model.h"
#include "geometry/assembly_checks.h"
#include "graph/encoder/grace_model.h"
#include "graph/grace_features.h"
#include "graph/planner/assembly_planner.h"
#include "samples/dataset/dataset_generation.h"
#include "samples/dataset/dataset_reading.h"

namespace {

using namespace feasiflow;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct ScoredMove {
  double score = 0.0, predicted_gain = 0.0;
  bool feasible = false;
};

// Every single move of a design by step_mm that the counterfactual searches may take
// (analysis::candidate_score), with the model's score of it, the gain the design's gradient map predicts, and
// the planner's verdict.
std::vector<ScoredMove> single_moves(const analysis::FeasibilityModel& model, const geometry::Assembly& design,
                                     const analysis::GradientMap& map, geometry::SegmentedMeshCache& cache, const graph::RobotConfig& robot,
                                     double step_mm) {
  const int components = geometry::contact_components(geometry::derive_assembly_geometry(design, cache));
  geometry::InterpenetrationChecker overlaps(robot.touch_tolerance_mm);
  std::vector<ScoredMove> moves;
  for (const auto& p : map.parts) {
    for (int axis = 0; axis < 2; ++axis) {
      for (const double sign : {1.0, -1.0}) {
        Eigen::Vector2d t = Eigen::Vector2d::Zero();
        t(axis) = sign * step_mm;
        const geometry::Assembly changed = geometry::moved(design, p.part, t);
        const geometry::AssemblyGeometry g = geometry::derive_assembly_geometry(changed, cache);
        const std::optional<double> score = analysis::candidate_score(model, g, components, overlaps);
        if (!score) continue;
        ScoredMove m;
        m.score = *score;
        m.predicted_gain = p.score_per_mm.dot(t);
        m.feasible = graph::AssemblyPlanner(robot).plan(g).status == graph::PlanStatus::feasible;
        moves.push_back(m);
      }
    }
  }
  return moves;
}

// Is a feasible move among the `top` moves of highest key?
template <class Key>
bool feasible_among_top(std::vector<ScoredMove> moves, std::size_t top, Key key) {
  std::stable_sort(moves.begin(), moves.end(), [&](const ScoredMove& a, const ScoredMove& b) { return key(a) > key(b); });
  moves.resize(std::min(top, moves.size()));
  return std::any_of(moves.begin(), moves.end(), [](const ScoredMove& m) { return m.feasible; });
}

}  // namespace

int main(int argc, char** argv) {
  graph::configure_process_for_torch();
  const std::filesystem::path model_folder = argc > 2 ? argv[1] : FEASIFLOW_SOURCE_DIR "/samples/data/model";
  std::filesystem::path data;
  if (argc > 2) {
    data = argv[2];
  } else {
    data = std::filesystem::temp_directory_path() / "feasiflow-bench-analysis";
    samples::DatasetOptions options;
    options.counts = {200, 100};
    options.seed = 5;
    samples::generate_dataset(options, data);
  }
  const std::size_t max_assemblies = argc > 3 ? std::stoul(argv[3]) : 40;
  const std::string split = argc > 4 ? argv[4] : "test";
  const analysis::FeasibilityModel model = analysis::FeasibilityModel::load(model_folder);
  std::vector<samples::LoadedAssembly> infeasible;
  for (auto& a : samples::load_assemblies(data, split, false)) {
    if (a.row.feasible == "false" && infeasible.size() < max_assemblies) infeasible.push_back(std::move(a));
  }
  std::printf("model %s, %zu infeasible %s assemblies of %s\n", model_folder.c_str(), infeasible.size(), split.c_str(), data.c_str());

  geometry::SegmentedMeshCache cache;
  constexpr int random_seeds = 5;
  constexpr int small_budget = 2;
  std::vector<double> budgets_mm{40.0, 60.0, analysis::CounterfactualOptions().max_total_mm};
  if (argc > 5) {
    budgets_mm.clear();
    std::stringstream list(argv[5]);
    for (std::string mm; std::getline(list, mm, ',');) budgets_mm.push_back(std::stod(mm));
  }
  // Per budget of displacement and per method (gradient, random).
  struct Tally {
    int verified = 0, verified_small = 0;
    std::vector<double> displacement, seconds;
  };
  std::vector<std::array<Tally, 2>> tally(budgets_mm.size());
  int agree = 0, agree_sensitivity = 0, diagnosed = 0;
  double chance = 0.0;
  int with_moves = 0, any_feasible = 0, top_score = 0, top_gradient = 0, top_six_score = 0;
  double random_move = 0.0;
  for (const auto& a : infeasible) {
    for (std::size_t b = 0; b < budgets_mm.size(); ++b) {
      for (int run = 0; run <= random_seeds; ++run) {
        analysis::CounterfactualOptions options;
        options.max_total_mm = budgets_mm[b];
        options.seed = static_cast<std::uint64_t>(run);
        const int method = run == 0 ? 0 : 1;
        const analysis::Counterfactual c = method == 0 ? analysis::search_counterfactual(model, a.assembly, cache, options)
                                                       : analysis::random_counterfactual(model, a.assembly, cache, options);
        Tally& t = tally[b][method];
        t.seconds.push_back(c.seconds);
        if (c.verified) {
          ++t.verified;
          t.verified_small += c.planner_runs <= small_budget;
          t.displacement.push_back(c.total_mm);
        }
      }
    }
    // One map serves both studies: the translation gradient for the moves, the sensitivities for
    // the diagnosis.
    const analysis::GradientMap map = analysis::gradient_map(model, a.assembly, cache);
    const std::vector<ScoredMove> moves = single_moves(model, a.assembly, map, cache, analysis::CounterfactualOptions().robot, 20.0);
    if (!moves.empty()) {
      const auto score = [](const ScoredMove& m) { return m.score; };
      ++with_moves;
      any_feasible += feasible_among_top(moves, moves.size(), score);
      top_score += feasible_among_top(moves, 1, score);
      top_six_score += feasible_among_top(moves, 6, score);
      top_gradient += feasible_among_top(moves, 1, [](const ScoredMove& m) { return m.predicted_gain; });
      random_move += static_cast<double>(std::count_if(moves.begin(), moves.end(), [](const ScoredMove& m) { return m.feasible; })) /
                     static_cast<double>(moves.size());
    }
    const auto reasons = analysis::blocking_reasons(a.assembly.label->reasons);
    if (!reasons.empty()) {
      const analysis::Diagnosis d = analysis::diagnose(map, reasons);
      agree += d.agree;
      // The other way to blame, by the largest feature sensitivity.
      agree_sensitivity += d.named.count(map.parts[static_cast<std::size_t>(analysis::parts_by_sensitivity(map).front())].id) > 0;
      chance += static_cast<double>(d.named.size()) / static_cast<double>(a.assembly.parts.size());
      ++diagnosed;
    }
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, infeasible.size()));
  const int runs = analysis::CounterfactualOptions().max_planner_runs;
  std::printf("verified counterfactuals, gradient-guided search against random moves with the same budget (mean of %d seeds):\n"
              "| budget | gradient, %d planner runs | random, %d runs | ratio | gradient, %d runs | random, %d runs | ratio | median "
              "displacement, gradient / random | time per assembly, gradient / random |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
              random_seeds, small_budget, small_budget, runs, runs);
  for (std::size_t b = 0; b < budgets_mm.size(); ++b) {
    const Tally &g = tally[b][0], &r = tally[b][1];
    const double g_all = g.verified, gs = g.verified_small, rs = r.verified_small / static_cast<double>(random_seeds),
                 ra = r.verified / static_cast<double>(random_seeds);
    std::printf("| %.0f mm | %.0f of %zu (%.0f %%) | %.1f (%.0f %%) | %.2f× | %.0f (%.0f %%) | %.1f (%.0f %%) | %.2f× | %.0f / %.0f mm | %.2f / %.2f s |\n",
                budgets_mm[b], gs, infeasible.size(), 100.0 * gs / n, rs, 100.0 * rs / n, rs > 0 ? gs / rs : 0.0, g_all, 100.0 * g_all / n, ra,
                100.0 * ra / n, ra > 0 ? g_all / ra : 0.0, median(g.displacement), median(r.displacement), median(g.seconds), median(r.seconds));
  }
  const double one_per_cent = std::max(1, with_moves) / 100.0;  // of the designs with a valid move
  std::printf("one move away (every valid 20 mm move of one part, each judged by the planner), %d designs: a feasible move exists for %d "
              "(%.0f %%); a random valid move is feasible %.0f %% of the time; the move of highest score is feasible for %d (%.0f %%), the "
              "one the gradient predicts best for %d (%.0f %%); a feasible move is among the 6 of highest score for %d (%.0f %%)\n",
              with_moves, any_feasible, any_feasible / one_per_cent, random_move / one_per_cent, top_score, top_score / one_per_cent, top_gradient,
              top_gradient / one_per_cent, top_six_score, top_six_score / one_per_cent);
  std::printf("diagnosis: the most blamed part (steepest ∂score/∂translation) is named by the planner in %d of %d designs (%.0f %%; a "
              "random part: %.0f %%); the part of largest feature sensitivity in %d (%.0f %%)\n",
              agree, diagnosed, diagnosed ? 100.0 * agree / diagnosed : 0.0, diagnosed ? 100.0 * chance / diagnosed : 0.0, agree_sensitivity,
              diagnosed ? 100.0 * agree_sensitivity / diagnosed : 0.0);
  return 0;
}
