// sequence: the assembly sequences GRACE finds for a design, step by step.
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>

#include "apps/commands.h"
#include "apps/geometry_options.h"
#include "apps/number_checks.h"
#include "common/output_schema.h"
#include "graph/encoder/grace_model.h"
#include "samples/dataset/dataset_reading.h"

namespace feasiflow::apps {

Command add_sequence_command(CLI::App& app) {
  struct Options {
    std::vector<std::string> assemblies;
    std::string model;
    double threshold = -1.0;
    bool json = false;
    geometry::GeometryOptions geometry;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("sequence", "Predict assembly sequences with a trained GRACE model (walk the parts whose "
                                                 "next-part probability exceeds the threshold).");
  sub->add_option("assemblies", o->assemblies, "assembly folders or assembly.json files")->required();
  sub->add_option("--model", o->model, "GRACE model folder")->required();
  sub->add_option("--threshold", o->threshold, "confidence threshold (default: the model's, 0.87)")->check(real_number(0.0, 1.0));
  sub->add_flag("--json", o->json, "print JSON (docs/formats.md, schema feasiflow.sequence): per design its sequences, step probabilities and score");
  add_geometry_options(sub, o->geometry, true);
  return {sub, [o] {
            const graph::GraceModel model = graph::GraceModel::load(o->model);
            nlohmann::json out = nlohmann::json::array();
            const auto loaded = samples::load_assembly_paths(o->assemblies, o->geometry);
            for (std::size_t i = 0; i < loaded.size(); ++i) {
              const samples::LoadedAssembly& a = loaded[i];
              const graph::SequencingResult r = model.sequence(a.graph, o->threshold);
              nlohmann::json sequences = nlohmann::json::array();
              for (const auto& s : r.sequences) {
                sequences.push_back({{"parts", s.parts}, {"step_probabilities", s.step_probabilities}, {"probability", s.probability}});
              }
              out.push_back({{"design", a.row.id}, {"path", o->assemblies[i]}, {"feasibility_score", r.feasibility_score}, {"sequences", sequences}});
              if (!o->json) {
                std::cout << fmt::format("{}: score {:.3f}, {} sequences\n", a.row.id, r.feasibility_score, r.sequences.size());
                for (std::size_t i = 0; i < r.sequences.size() && i < 5; ++i) {
                  std::cout << fmt::format("  {:.3f}  {}\n", r.sequences[i].probability, fmt::join(r.sequences[i].parts, " → "));
                }
              }
            }
            if (o->json) std::cout << common::with_schema("sequence", {{"model", o->model}, {"designs", out}}).dump(2) << "\n";
            return 0;
          }};
}

}  // namespace feasiflow::apps
