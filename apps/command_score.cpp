// score: designs scored by a feasibility model or an ensemble, with the score's terms, δ and the verdict.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>
#include <optional>

#include "analysis/model/feasibility_scorer.h"
#include "apps/commands.h"
#include "apps/design_names.h"
#include "apps/geometry_options.h"
#include "apps/mpi_world.h"
#include "common/input_error.h"
#include "common/output_schema.h"
#include "samples/dataset/dataset_reading.h"

namespace feasiflow::apps {

Command add_score_command(CLI::App& app) {
  struct Options {
    std::vector<std::string> assemblies;
    std::string model;
    bool json = false;
    std::string flow_weights = "float32";
    geometry::GeometryOptions geometry;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("score", "Score assembly designs: the model's score of their embedding (log q with its base and "
                                              "log-det terms, or the near-miss ratio) against δ, or outside the model's domain. Exit code 0 if all are predicted feasible, 3 if any inside the "
                                              "domain is not, else 5 if any is outside it.");
  sub->add_option("assemblies", o->assemblies, "assembly folders or assembly.json files")->required();
  sub->add_option("--model", o->model, "feasibility model folder (from train-flow or experiment), or an ensemble's (from ensemble)")->required();
  sub->add_flag("--json", o->json, "print JSON: per assembly the score, log q and its terms, δ and the verdict (an ensemble: its members' scores)");
  sub->add_option("--flow-weights", o->flow_weights,
                  "the flow's coupling weights as scored: float32 as trained, or fp16/bf16 (half the bytes: about 2.5x faster for one design "
                  "of a deep flow, log q changed in its last digits)")
      ->check(CLI::IsMember({"float32", "fp16", "bf16"}))
      ->capture_default_str();
  add_geometry_options(sub, o->geometry, true);
  return {sub, [o, sub] {
            // Under mpirun each rank scores its block of designs (whole encoder batches, so the
            // numbers are those of one process) and rank 0 prints them all in input order.
            const auto work = [&](const RankShare share) {
              // One model, or an ensemble of several (ensemble.json): its members' scores beside.
              const std::unique_ptr<analysis::FeasibilityScorer> model = analysis::load_feasibility_scorer(o->model);
              if (o->flow_weights != "float32") {
                try {
                  model->set_flow_precision(o->flow_weights == "fp16" ? flow::WeightPrecision::float16 : flow::WeightPrecision::bfloat16);
                } catch (const std::invalid_argument&) {
                  throw common::InputError(o->model, "--flow-weights", "a weight of the flow does not fit " + o->flow_weights + " (use bf16)");
                }
              }
              const std::vector<std::string> mine(o->assemblies.begin() + static_cast<std::ptrdiff_t>(share.begin),
                                                  o->assemblies.begin() + static_cast<std::ptrdiff_t>(share.end));
              const auto loaded = samples::load_assembly_paths(mine, model_geometry(sub, o->geometry, model->geometry_options()));
              const std::vector<analysis::FeasibilityScore> scores = model->score(samples::graphs_of(loaded), samples::ids_of(loaded));
              const std::string score_name = model->score_name();
              const double delta = model->threshold();
              nlohmann::json rows = nlohmann::json::array();
              const std::vector<std::string> names = design_display_names(samples::ids_of(loaded), mine);
              for (std::size_t i = 0; i < loaded.size(); ++i) {
                const analysis::FeasibilityScore& s = scores[i];
                // A design is named by its assembly.json name and the path it was given as; the
                // verdict is null outside the domain, where the score says nothing.
                const std::string& name = names[i];
                nlohmann::json row = {{"design", loaded[i].row.id}, {"path", mine[i]}, {"score", s.score}, {"score_name", score_name},
                                      {"log_q", s.log_q}, {"base", s.base}, {"log_det", s.log_det}, {"delta", delta},
                                      {"feasible", s.out_of_domain.empty() ? nlohmann::json(s.feasible) : nlohmann::json()},
                                      {"status", analysis::status(s)}, {"out_of_domain", s.out_of_domain},
                                      {"text", fmt::format("{}: {}: {}", name, analysis::score_text(s, model->score_kind(), score_name, delta), analysis::verdict_text(s))}};
                if (!s.member_scores.empty()) row["member_scores"] = s.member_scores;
                rows.push_back(std::move(row));
              }
              return nlohmann::json{{"rows", rows}, {"has_domain", model->has_domain()}}.dump();
            };
            const auto finish = [&](const std::vector<std::string>& ranks) {
              nlohmann::json out = nlohmann::json::array();
              bool any_infeasible = false, any_outside = false, has_domain = true;
              for (const std::string& bytes : ranks) {
                const nlohmann::json part = nlohmann::json::parse(bytes);
                has_domain = has_domain && part.at("has_domain").get<bool>();
                for (nlohmann::json row : part.at("rows")) {
                  const bool outside = !row.at("out_of_domain").empty();
                  any_outside = any_outside || outside;
                  any_infeasible = any_infeasible || (!outside && !row.at("feasible").get<bool>());
                  if (!o->json) std::cout << row.at("text").get<std::string>() << "\n";
                  row.erase("text");
                  out.push_back(std::move(row));
                }
              }
              if (o->json) std::cout << common::with_schema("score", {{"model", o->model}, {"designs", out}}).dump(2) << "\n";
              if (!has_domain) spdlog::warn("{}: the model records no domain (made before domains): designs unlike its training ones are not flagged", o->model);
              return any_infeasible ? 3 : any_outside ? 5 : 0;
            };
            return run_across_ranks(o->assemblies.size(), graph::kEmbeddingBatchDesigns, work, finish);
          }};
}

}  // namespace feasiflow::apps
