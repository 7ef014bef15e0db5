// ensemble: several feasibility models made one.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <memory>

#include "analysis/model/ensemble_model.h"
#include "analysis/model/feasibility_model.h"
#include "apps/commands.h"
#include "apps/progress.h"
#include "common/input_error.h"

namespace feasiflow::apps {

Command add_ensemble_command(CLI::App& app) {
  struct Options {
    std::string data, out;
    std::vector<std::string> models;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("ensemble", "Make one model of several (e.g. near-miss ratio models on GRACE trainings of other seeds): each "
                                                 "member's score standardised by its mean and deviation over the data set's val designs, "
                                                 "averaged, δ by Youden's J on val — the ensemble row of evaluate, as a model score takes.");
  sub->add_option("--data", o->data, "the data set the members were trained on (its val split)")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--model", o->models, "a member's feasibility model folder (at least two)")->required();
  sub->add_option("--out", o->out, "the ensemble's folder (ensemble.json, member_<k>/)")->required();
  return {sub, [o] {
            if (o->models.size() < 2) throw common::InputError("--model", "", "an ensemble needs at least two models");
            analysis::EnsembleModel::check_folder(o->out, "--out");
            const auto val = load_split(o->data, "val", false);
            if (val.empty()) throw common::InputError(o->data + "/manifest.csv", "split", "no val assemblies");
            const std::vector<bool> labels = samples::feasible_labels(val);
            if (std::count(labels.begin(), labels.end(), true) == 0 || std::count(labels.begin(), labels.end(), false) == 0) {
              throw common::InputError(o->data + "/manifest.csv", "feasible", "the val split needs feasible and infeasible designs for δ");
            }
            std::vector<analysis::FeasibilityModel> members;
            for (const std::string& m : o->models) members.push_back(analysis::FeasibilityModel::load(m));
            const analysis::EnsembleModel e = analysis::EnsembleModel::fit(std::move(members), o->models, samples::graphs_of(val), samples::ids_of(val), labels);
            e.save(o->out);
            spdlog::info("the ensemble of {} models: val AUROC {:.4f}; δ = {:.3f} (Youden: val TPR {:.3f}, FPR {:.3f}); wrote {}", o->models.size(),
                         e.report["val_auroc"].get<double>(), e.delta, e.report["delta"]["val_tpr"].get<double>(),
                         e.report["delta"]["val_fpr"].get<double>(), o->out);
            return 0;
          }};
}

}  // namespace feasiflow::apps
