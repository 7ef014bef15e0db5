// fit-domain: records in a feasibility model what it was trained on.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <memory>

#include "analysis/model/feasibility_model.h"
#include "apps/commands.h"
#include "apps/progress.h"
#include "common/input_error.h"

namespace feasiflow::apps {

Command add_fit_domain_command(CLI::App& app) {
  struct Options {
    std::string model, data;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("fit-domain", "Record in a feasibility model what it was trained on (part types, part counts and sizes, "
                                                   "the validation designs' log q and embedding distances) from its data set, for a model "
                                                   "made before models recorded it; rewrites model.json only.");
  sub->add_option("--model", o->model, "feasibility model folder")->required();
  sub->add_option("--data", o->data, "the data set it was trained on (its train and val splits)")->required()->check(CLI::ExistingDirectory);
  return {sub, [o] {
            analysis::FeasibilityModel model = analysis::FeasibilityModel::load(o->model);
            const auto train = load_split(o->data, "train", true), val = load_split(o->data, "val", false);
            if (train.empty()) throw common::InputError(o->data + "/manifest.csv", "split", "no train assemblies");
            if (val.empty()) throw common::InputError(o->data + "/manifest.csv", "split", "no val assemblies");
            const Eigen::MatrixXd train_embeddings = model.embed(samples::graphs_of(train)), val_embeddings = model.embed(samples::graphs_of(val));
            model.domain = analysis::fit_model_domain(samples::graphs_of(train), train_embeddings, val_embeddings,
                                                      model.flow.score(val_embeddings).log_q);
            model.save_description(o->model);
            const analysis::ModelDomain& d = *model.domain;
            spdlog::info("{}: trained on {} parts of {}, {:.0f}–{:.0f} mm long; validation log q from {:.1f} (median {:.1f})", o->model,
                         d.min_parts == d.max_parts ? std::to_string(d.min_parts) : fmt::format("{}–{}", d.min_parts, d.max_parts),
                         fmt::join(d.part_types, ", "), d.min_part_length_mm, d.max_part_length_mm, d.val_log_q_min, d.val_log_q_median);
            return 0;
          }};
}

}  // namespace feasiflow::apps
