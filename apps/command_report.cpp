// report: the batch HTML/PNG/JSON report of a set of designs.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <iostream>
#include <memory>

#include "analysis/experiment/table1_experiment.h"
#include "analysis/explanations/explain_design.h"
#include "apps/commands.h"
#include "apps/geometry_options.h"
#include "apps/progress.h"
#include "common/input_error.h"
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
                                               "model: renders, log q against δ, gradient maps, counterfactuals, plots.");
  sub->add_option("assemblies", o->assemblies, "assembly folders or assembly.json files");
  sub->add_option("--data", o->data, "a data set instead: its --split (with ROC and Table 1 when it has train and val splits)")
      ->check(CLI::ExistingDirectory);
  sub->add_option("--split", o->split, "the data set split to report")->capture_default_str();
  sub->add_option("--model", o->model, "feasibility model folder")->required();
  sub->add_option("--out", o->out, "report folder")->required();
  sub->add_flag("--fail-on-infeasible", o->fail_on_infeasible, "exit with code 3 when any design is predicted infeasible, else 5 when any is outside the model's domain (for CI)");
  sub->add_flag("--no-counterfactuals", o->no_counterfactuals, "skip the counterfactual search for infeasible designs");
  sub->add_option("--robot", o->robot, "robot config JSON for the planner (counterfactuals)");
  add_geometry_options(sub, o->report.geometry, true);
  return {sub, [o] {
            const geometry::GeometryOptions& geometry = o->report.geometry;
            reports::check_report_folder(o->out);  // before minutes of work
            if (o->assemblies.empty() == o->data.empty()) {
              throw common::InputError("report", "", "give either assembly folders or --data DIR");
            }
            const analysis::FeasibilityModel model = analysis::FeasibilityModel::load(o->model);
            std::vector<reports::ReportDesign> designs;
            std::optional<analysis::Evaluation> evaluation;
            if (!o->data.empty()) {
              const auto manifest = samples::read_manifest(o->data);
              const bool has_train_val = std::any_of(manifest.begin(), manifest.end(), [](const auto& r) { return r.split == "train"; }) &&
                                         std::any_of(manifest.begin(), manifest.end(), [](const auto& r) { return r.split == "val"; });
              auto chosen = load_split(o->data, o->split, false, geometry);
              if (chosen.empty()) throw common::InputError(o->data + "/manifest.csv", "split", "no " + o->split + " assemblies");
              if (has_train_val && o->split == "test") {
                analysis::DatasetSplits splits{load_split(o->data, "train", true, geometry), load_split(o->data, "val", false, geometry), chosen,
                                               samples::dataset_robot(o->data), samples::dataset_catalog(o->data)};
                evaluation = analysis::evaluate_classifiers({&model}, splits);
              }
              for (auto& a : chosen) designs.push_back({a.row.id, std::move(a.assembly), {}});
            } else {
              for (const auto& path : o->assemblies) {
                geometry::Assembly a = geometry::read_assembly(path);
                designs.push_back({a.name, std::move(a), {}});
              }
            }
            // The explanations first (the report presents them): the labels' reasons, and a
            // counterfactual for each design the flow scores infeasible.
            analysis::ExplainOptions explain;
            explain.counterfactual = o->no_counterfactuals ? analysis::CounterfactualSearch::none
                                                           : analysis::CounterfactualSearch::if_predicted_infeasible;
            if (!o->robot.empty()) explain.search.robot = graph::read_robot_config(o->robot);
            {
              geometry::SegmentedMeshCache cache(geometry);
              Progress progress("explaining", designs.size());
              for (auto& d : designs) {
                d.explanation = analysis::explain_design(model, d.assembly, cache, explain);
                progress.step();
              }
            }
            std::unique_ptr<Progress> progress;
            const reports::ReportSummary s = reports::write_report(model, designs, evaluation, o->report, o->out, [&](std::size_t, std::size_t total) {
              if (!progress) progress = std::make_unique<Progress>("reporting", total);
              progress->step();
            });
            progress.reset();
            std::cout << fmt::format("{} designs: {} predicted feasible, {} predicted infeasible; {:.2f} s per design\n", s.designs,
                                     s.predicted_feasible, s.predicted_infeasible, s.seconds_per_design);
            if (s.outside_domain > 0) std::cout << fmt::format("{} designs outside the model's domain: no verdict\n", s.outside_domain);
            std::cout << "report: " << (std::filesystem::path(o->out) / "index.html").string() << "\n";
            if (!o->fail_on_infeasible) return 0;
            return s.predicted_infeasible > 0 ? 3 : s.outside_domain > 0 ? 5 : 0;
          }};
}

}  // namespace feasiflow::apps
