// evaluate: the test split scored by every classifier (Table 1's rows).
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <iostream>
#include <memory>

#include "analysis/experiment/table1_experiment.h"
#include "analysis/model/feasibility_model.h"
#include "apps/commands.h"
#include "apps/mpi_world.h"
#include "apps/number_checks.h"
#include "apps/progress.h"
#include "common/input_error.h"
#include "geometry/geometry_options_json.h"
#include "graph/planner/robot_config.h"

namespace feasiflow::apps {

Command add_evaluate_command(CLI::App& app) {
  struct Options {
    std::string data, out;
    std::vector<std::string> models;
    int near_misses = analysis::kNearMissVariants;
    bool ensemble = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("evaluate", "Score the test split with every classifier (each --model, OC-SVM and GRACE "
                                                 "sequencing on the first model's encoder); write table1.md, results.json, scores.csv.");
  sub->add_option("--data", o->data, "data set folder (manifest.csv)")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--model", o->models, "feasibility model folder (repeat for several)")->required();
  sub->add_option("--out", o->out, "folder for table1.md, results.json, scores.csv")->required();
  sub->add_option("--near-misses", o->near_misses,
                  "near-miss designs per feasible train design (one part moved 5–20 mm) for the likelihood-ratio row; 0: no such row")
      ->check(whole_int(0, 100))
      ->capture_default_str();
  sub->add_flag("--ensemble", o->ensemble,
                "a row more: the models' ensemble (each model's scores standardised over the val designs, then averaged; "
                "e.g. models on several GRACE trainings)");
  return {sub, [o] {
            if (o->ensemble && o->models.size() < 2) throw common::InputError("--ensemble", "", "needs at least two --model");
            // Under mpirun each rank loads and measures its block of every split (whole encoder
            // batches, so the numbers are those of one process); rank 0 joins the blocks, fits and
            // scores the classifiers and writes the files.
            const std::vector<std::pair<std::string, bool>> splits{{"train", true}, {"val", false}, {"test", false}};
            std::vector<std::vector<samples::ManifestRow>> rows;
            for (const auto& [split, feasible_only] : splits) {
              rows.push_back(samples::manifest_rows(o->data, split, feasible_only));
              if (rows.back().empty()) throw common::InputError(o->data + "/manifest.csv", "split", "a train, val and test split are needed");
            }
            samples::feasible_labels(rows[1]);  // a design without a label: refused before any work
            samples::feasible_labels(rows[2]);
            std::vector<analysis::FeasibilityModel> models;
            for (const auto& m : o->models) models.push_back(analysis::FeasibilityModel::load(m));
            // The designs' geometry is derived once, with the models' options: they must agree.
            const geometry::GeometryOptions geometry = models.front().geometry;
            for (std::size_t m = 1; m < models.size(); ++m) {
              if (!geometry::same_geometry_options(models[m].geometry, geometry)) {
                throw common::InputError(o->models[m], "geometry", "its geometry options differ from " + o->models.front() + "'s: evaluate them apart");
              }
            }
            std::vector<const analysis::FeasibilityModel*> pointers;
            for (const auto& m : models) pointers.push_back(&m);
            const graph::RobotConfig robot = samples::dataset_robot(o->data);
            const common::PartCatalog catalog = samples::dataset_catalog(o->data);
            const MpiWorld& world = MpiWorld::get();
            const auto work = [&](RankShare) {
              nlohmann::json blocks = nlohmann::json::array();
              for (std::size_t s = 0; s < splits.size(); ++s) {
                const RankShare share = world.share(rows[s].size(), graph::kEmbeddingBatchDesigns);
                const std::vector<samples::ManifestRow> mine(rows[s].begin() + static_cast<std::ptrdiff_t>(share.begin),
                                                             rows[s].begin() + static_cast<std::ptrdiff_t>(share.end));
                std::unique_ptr<Progress> progress;
                const auto loaded = samples::load_rows(
                    o->data, mine,
                    [&](std::size_t, std::size_t total) {
                      if (!progress) progress = std::make_unique<Progress>("loading " + splits[s].first, total);
                      progress->step();
                    },
                    geometry);
                progress.reset();
                const std::string bytes = analysis::measurements_to_bytes(
                    analysis::measure_designs(pointers, loaded, robot, catalog, s > 0, s == 0 ? o->near_misses : 0, geometry));
                blocks.push_back(nlohmann::json::binary(std::vector<std::uint8_t>(bytes.begin(), bytes.end())));
              }
              const std::vector<std::uint8_t> cbor = nlohmann::json::to_cbor(blocks);
              return std::string(cbor.begin(), cbor.end());
            };
            const auto finish = [&](const std::vector<std::string>& ranks) {
              std::vector<std::vector<analysis::DesignMeasurements>> per_split(splits.size());
              for (const std::string& bytes : ranks) {
                const nlohmann::json blocks = nlohmann::json::from_cbor(bytes);
                for (std::size_t s = 0; s < splits.size(); ++s) {
                  const auto& binary = blocks.at(s).get_binary();
                  per_split[s].push_back(analysis::measurements_from_bytes(std::string(binary.begin(), binary.end())));
                }
              }
              analysis::Evaluation e =
                  analysis::evaluate_measurements(pointers, analysis::join_measurements(per_split[0]), analysis::join_measurements(per_split[1]),
                                                  analysis::join_measurements(per_split[2]), catalog);
              if (o->ensemble) analysis::add_model_ensemble(e, 0, pointers.size());
              analysis::write_evaluation(e, {{"data", o->data}, {"models", o->models}}, o->out);
              std::cout << analysis::table1_markdown(e, analysis::evaluation_metrics(e));
              spdlog::info("wrote {}/table1.md, results.json, scores.csv", o->out);
              return 0;
            };
            // One item per rank: each takes its shares of the splits itself.
            return run_across_ranks(static_cast<std::size_t>(world.size()), 1, work, finish);
          }};
}

}  // namespace feasiflow::apps
