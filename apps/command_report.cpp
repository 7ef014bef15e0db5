// report: the batch HTML/PNG/JSON report of a set of designs.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>
#include <optional>

#include "analysis/experiment/table1_experiment.h"
#include "analysis/explanations/explain_design.h"
#include "apps/commands.h"
#include "apps/geometry_options.h"
#include "apps/mpi_world.h"
#include "apps/progress.h"
#include "common/input_error.h"
#include "common/staged_folder.h"
#include "graph/planner/robot_config.h"
#include "reports/report.h"

namespace feasiflow::apps {

Command add_report_command(CLI::App& app) {
  struct Options {
    std::string model, data, split = "test", out, robot;
    std::vector<std::string> assemblies;
    bool fail_on_infeasible = false, no_counterfactuals = false;
    reports::ReportOptions report;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("report", "Write an HTML report (index.html, summary.json, PNGs) of designs scored by a feasibility "
                                               "model or ensemble: renders, the score (log q, the near-miss ratio or an ensemble's) against δ, gradient maps, counterfactuals, plots.");
  sub->add_option("assemblies", o->assemblies, "assembly folders or assembly.json files");
  sub->add_option("--data", o->data, "a data set instead: its --split (with ROC and Table 1 when it has train and val splits)")
      ->check(CLI::ExistingDirectory);
  sub->add_option("--split", o->split, "the data set split to report")->check(CLI::IsMember({"train", "val", "test"}))->capture_default_str();
  sub->add_option("--model", o->model, "feasibility model folder, or an ensemble's (from ensemble)")->required();
  sub->add_option("--out", o->out, "report folder")->required();
  sub->add_flag("--fail-on-infeasible", o->fail_on_infeasible, "exit with code 3 when any design is predicted infeasible, else 5 when any is outside the model's domain (for CI)");
  sub->add_flag("--no-counterfactuals", o->no_counterfactuals, "skip the counterfactual search for infeasible designs");
  sub->add_option("--robot", o->robot, "the planner's robot cell for counterfactuals: paper, general, or a cell file; default: the model's");
  add_geometry_options(sub, o->report.geometry, true);
  return {sub, [o, sub] {
            const auto start = std::chrono::steady_clock::now();
            const MpiWorld& world = MpiWorld::get();
            const std::filesystem::path target = reports::check_report_folder(o->out);  // before minutes of work
            if (o->assemblies.empty() == o->data.empty()) {
              throw common::InputError("report", "", "give either assembly folders or --data DIR");
            }
            // One model, or an ensemble (ensemble.json): every view takes either.
            const std::unique_ptr<analysis::FeasibilityScorer> scorer = analysis::load_feasibility_scorer(o->model);
            const analysis::FeasibilityScorer& model = *scorer;
            o->report.geometry = model_geometry(sub, o->report.geometry, model.geometry_options());
            const geometry::GeometryOptions& geometry = o->report.geometry;
            std::vector<reports::ReportDesign> designs;
            std::vector<samples::LoadedAssembly> chosen;
            bool evaluate = false;  // Table 1 and the ROC of the data set's classifiers, in the report's last step
            if (!o->data.empty()) {
              const auto manifest = samples::read_manifest(o->data);
              const bool has_train_val = std::any_of(manifest.begin(), manifest.end(), [](const auto& r) { return r.split == "train"; }) &&
                                         std::any_of(manifest.begin(), manifest.end(), [](const auto& r) { return r.split == "val"; });
              chosen = load_split(o->data, o->split, false, geometry);
              if (chosen.empty()) throw common::InputError(o->data + "/manifest.csv", "split", "no " + o->split + " assemblies");
              // Table 1 and the ROC compare the classes: a test split of one class gets neither.
              const bool both_classes = std::any_of(chosen.begin(), chosen.end(), [](const auto& a) { return a.row.feasible == "true"; }) &&
                                        std::any_of(chosen.begin(), chosen.end(), [](const auto& a) { return a.row.feasible == "false"; });
              evaluate = has_train_val && o->split == "test" && both_classes;
              if (has_train_val && o->split == "test" && !both_classes) {
                spdlog::warn("{}: the test split holds one class only: no Table 1 or ROC in the report", o->data);
              }
              for (const auto& a : chosen) designs.push_back({a.row.id, (std::filesystem::path(o->data) / a.row.id).string(), a.assembly, {}});
            } else {
              for (const auto& path : o->assemblies) {
                geometry::Assembly a = geometry::read_assembly(path);
                designs.push_back({a.name, path, std::move(a), {}});
              }
            }
            const reports::ScoredDesigns scored = reports::score_designs(model, designs, o->report);
            // The explanations (the report presents them): the labels' reasons, and a
            // counterfactual for each design the flow scores infeasible.
            analysis::ExplainOptions explain;
            explain.counterfactual = o->no_counterfactuals ? analysis::CounterfactualSearch::none
                                                           : analysis::CounterfactualSearch::if_predicted_infeasible;
            explain.search.robot = o->robot.empty() ? model.robot_cell() : graph::robot_config_named(o->robot);
            // Rank 0 makes the staging folder; every rank writes its designs' images into it.
            std::optional<common::StagedFolder> staged;
            if (world.is_root()) {
              try {
                staged.emplace(o->out, "summary.json", "--out", "feasiflow report");
              } catch (...) {
                world.broadcast(0);
                throw;
              }
            }
            if (world.broadcast(1) == 0) throw common::InputError(o->out, "--out", "rank 0 could not make the report's staging folder");
            const std::filesystem::path folder = common::staging_folder_of(target);
            const auto work = [&](RankShare share) {
              {
                geometry::SegmentedMeshCache cache(geometry);
                Progress progress("explaining", share.end - share.begin);
                for (std::size_t i = share.begin; i < share.end; ++i) {
                  designs[i].explanation = analysis::explain_design(model, designs[i].assembly, cache, explain);
                  progress.step();
                }
              }
              Progress progress("reporting", share.end - share.begin);
              return reports::write_report_sections(model, designs, scored, o->report, folder, share.begin, share.end, [&] { progress.step(); });
            };
            const auto finish = [&](const std::vector<std::string>& sections) {
              std::optional<analysis::Evaluation> evaluation;
              if (evaluate) {
                analysis::DatasetSplits splits{load_split(o->data, "train", true, geometry), load_split(o->data, "val", false, geometry),
                                               std::move(chosen), samples::dataset_robot(o->data), samples::dataset_catalog(o->data), geometry};
                evaluation = analysis::evaluate_scorer(model, splits);
              }
              const reports::ReportSummary s = reports::finish_report(model, designs, scored, evaluation, o->report, folder, sections);
              staged->commit();
              const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
              std::cout << fmt::format("{} designs: {} predicted feasible, {} predicted infeasible; {:.2f} s per design\n", s.designs,
                                       s.predicted_feasible, s.predicted_infeasible, seconds / static_cast<double>(s.designs));
              if (s.outside_domain > 0) std::cout << fmt::format("{} designs outside the model's domain: no verdict\n", s.outside_domain);
              std::cout << "report: " << (std::filesystem::path(o->out) / "index.html").string() << "\n";
              if (!o->fail_on_infeasible) return 0;
              return s.predicted_infeasible > 0 ? 3 : s.outside_domain > 0 ? 5 : 0;
            };
            return run_across_ranks(designs.size(), 1, work, finish);
          }};
}

}  // namespace feasiflow::apps
