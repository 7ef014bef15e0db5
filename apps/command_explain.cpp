// explain: why the model scores a design as it does (gradient map, counterfactual, the planner's
// reasons).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <iostream>
#include <memory>

#include "analysis/model/feasibility_scorer.h"
#include "analysis/explanations/explain_design.h"
#include "apps/commands.h"
#include "apps/geometry_options.h"
#include "apps/number_checks.h"
#include "common/atomic_file.h"
#include "common/output_schema.h"
#include "common/readable_number.h"
#include "common/staged_folder.h"
#include "geometry/assembly.h"

namespace feasiflow::apps {

namespace {

// The design with its mesh references rewritten relative to folder, where it will be written.
geometry::Assembly relocated(geometry::Assembly design, const std::filesystem::path& folder) {
  for (auto& part : design.parts) {
    part.mesh_ref = std::filesystem::relative(std::filesystem::absolute(part.mesh_file), std::filesystem::absolute(folder)).generic_string();
  }
  return design;
}

// The explanation on stdout: the score against δ, the parts by blame, the planner's reasons, the
// counterfactual's moves.
void print_explanation(const analysis::DesignExplanation& e) {
  const analysis::GradientMap& map = e.map;
  std::cout << fmt::format("{}: {}: {}\n", e.design, analysis::score_text(map.score, map.score_kind, map.score_name, map.delta), analysis::verdict_text(map.score));
  std::cout << fmt::format("parts by blame (sensitivity: |Δ{0}| per σ of each feature; ∂{0}/∂x, ∂y per mm):\n", map.score_name);
  for (int p : analysis::parts_by_sensitivity(map)) {
    const auto& a = map.parts[static_cast<std::size_t>(p)];
    const bool named = e.diagnosis && e.diagnosis->named.count(a.id) > 0;
    std::cout << fmt::format("  {:<8} {:8.3f}   {:+.4f} {:+.4f}{}\n", a.id, a.sensitivity, a.score_per_mm.x(), a.score_per_mm.y(),
                             named ? "   ← named by the planner" : "");
  }
  if (!e.reasons.empty()) {
    std::cout << "planner's reasons (deepest partial sequence):\n";
    for (const auto& r : e.reasons) {
      std::cout << fmt::format("  {}: {}{}\n", r.part, graph::to_string(r.constraint),
                               r.parts.empty() ? "" : fmt::format(" ({})", fmt::join(r.parts, ", ")));
    }
  }
  if (e.counterfactual) {
    const analysis::Counterfactual& c = *e.counterfactual;
    std::cout << fmt::format("counterfactual: {} move(s), {:.0f} mm in all, {} {} → {}, planner: {}{}\n", c.moves.size(), c.total_mm,
                             map.score_name, common::readable_number(c.score_before), common::readable_number(c.score_after),
                             analysis::planner_status_name(c), c.verified ? " (verified)" : "");
    for (const auto& m : c.moves) std::cout << fmt::format("  move {} by ({:+.0f}, {:+.0f}) mm\n", m.part, m.translation_mm.x(), m.translation_mm.y());
  }
}

}  // namespace

Command add_explain_command(CLI::App& app) {
  struct Options {
    std::string assembly, model, out, robot;
    bool plan = false, counterfactual = false;
    analysis::CounterfactualOptions search;
    geometry::GeometryOptions geometry;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("explain", "Explain a design's score: ∂score (log q or the near-miss ratio) per part, surface and contact and per part translation "
                                                "(gradient_map.json); the planner's reasons beside the parts it blames; a counterfactual.");
  sub->add_option("assembly", o->assembly, "assembly folder or assembly.json")->required();
  sub->add_option("--model", o->model, "feasibility model folder, or an ensemble's (from ensemble)")->required();
  sub->add_option("--out", o->out, "folder for gradient_map.json (and counterfactual/)")->required();
  sub->add_flag("--plan", o->plan, "run the planner for its reasons (otherwise the design's label is used when it has one)");
  sub->add_flag("--counterfactual", o->counterfactual, "search part moves that make the design feasible (planner-verified)");
  sub->add_option("--max-displacement", o->search.max_total_mm, "counterfactual budget: total displacement of all moves, mm")
      ->check(positive_real())
      ->capture_default_str();
  sub->add_option("--planner-runs", o->search.max_planner_runs, "counterfactual budget: designs the planner judges, the given one included")
      ->check(whole_int(1))
      ->capture_default_str();
  sub->add_option("--robot", o->robot, "the planner's robot cell: paper, general, or a cell file (docs/robot-cells.md); default: the model's");
  add_geometry_options(sub, o->geometry, true);
  return {sub, [o, sub] {
            // The inputs first: a bad model or design leaves no output folder behind.
            // A model or an ensemble: the map and the search take any scorer.
            const std::unique_ptr<analysis::FeasibilityScorer> model = analysis::load_feasibility_scorer(o->model);
            const geometry::Assembly design = geometry::read_assembly(o->assembly);
            // Written whole or not at all: a design that fails (a missing mesh) leaves no folder.
            common::StagedFolder staged(o->out, "gradient_map.json", "--out", "feasiflow explain");
            const std::filesystem::path out = staged.path();
            analysis::ExplainOptions options;
            options.plan = o->plan;
            options.counterfactual = o->counterfactual ? analysis::CounterfactualSearch::always : analysis::CounterfactualSearch::none;
            options.search = o->search;
            options.search.robot = o->robot.empty() ? model->robot_cell() : graph::robot_config_named(o->robot);
            geometry::SegmentedMeshCache cache(model_geometry(sub, o->geometry, model->geometry_options()));
            const analysis::DesignExplanation e = analysis::explain_design(*model, design, cache, options);
            print_explanation(e);
            nlohmann::json doc = analysis::to_json(e);
            doc["design"] = design.name;
            doc["path"] = o->assembly;
            if (e.counterfactual && !e.counterfactual->moves.empty()) {
              const std::filesystem::path folder = out / "counterfactual";
              std::filesystem::create_directories(folder);
              common::write_file_atomically(folder / "assembly.json",
                                            geometry::assembly_to_json(relocated(e.counterfactual->design, folder)).dump(2) + "\n");
              doc["counterfactual"]["assembly"] = "counterfactual/assembly.json";
            }
            common::write_file_atomically(out / "gradient_map.json", common::with_schema("gradient_map", doc).dump(2) + "\n");
            staged.commit();
            spdlog::info("wrote {}", (std::filesystem::path(o->out) / "gradient_map.json").string());
            return 0;
          }};
}

}  // namespace feasiflow::apps
