// analyse: the data set views of the paper's discussion (likelihood ablation, t-SNE of input and
// latent space, similarity matrices).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <iostream>
#include <memory>

#include "analysis/discussion/cosine_similarity.h"
#include "analysis/discussion/likelihood_ablation.h"
#include "analysis/discussion/tsne.h"
#include "analysis/model/feasibility_model.h"
#include "analysis/model/feasibility_scorer.h"
#include "apps/commands.h"
#include "apps/number_checks.h"
#include "apps/progress.h"
#include "common/atomic_file.h"
#include "common/input_error.h"
#include "common/output_schema.h"
#include "common/readable_number.h"
#include "common/staged_folder.h"

namespace feasiflow::apps {

Command add_analyse_command(CLI::App& app) {
  struct Options {
    std::string data, model, out, split = "test";
    analysis::TsneOptions tsne;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("analyse", "The paper's discussion on a data set split: likelihood ablation (ablation.json), t-SNE of "
                                                "the flow's input and latent space (tsne.json), cosine-similarity matrices (similarity.json).");
  sub->add_option("--data", o->data, "data set folder (manifest.csv)")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--model", o->model, "feasibility model folder, or an ensemble's (its first member's flow is analysed)")->required();
  sub->add_option("--out", o->out, "output folder")->required();
  sub->add_option("--split", o->split, "split to analyse (all: every labelled assembly)")
      ->check(CLI::IsMember({"train", "val", "test", "all"}))
      ->capture_default_str();
  sub->add_option("--perplexity", o->tsne.perplexity, "t-SNE perplexity")->check(positive_real())->capture_default_str();
  sub->add_option("--iterations", o->tsne.iterations, "t-SNE iterations")->check(whole_int(1))->capture_default_str();
  sub->add_option("--seed", o->tsne.seed, "t-SNE seed")->check(whole_number(0))->capture_default_str();
  return {sub, [o] {
            // The discussion's views are of a flow: an ensemble's first member's (its other members alike).
            const std::unique_ptr<analysis::FeasibilityScorer> scorer = analysis::load_feasibility_scorer(o->model);
            const analysis::FeasibilityModel& model = *scorer->models().front();
            if (scorer->models().size() > 1) spdlog::info("{}: an ensemble of {}: the views of its first member's flow", o->model, scorer->models().size());
            common::StagedFolder staged(o->out, "ablation.json", "--out", "feasiflow analyse");
            const std::filesystem::path out = staged.path();
            std::vector<samples::LoadedAssembly> loaded;
            for (auto& a : load_split(o->data, o->split == "all" ? "" : o->split, false, model.geometry)) {
              if (a.row.feasible == "true" || a.row.feasible == "false") loaded.push_back(std::move(a));
            }
            if (loaded.empty()) throw common::InputError(o->data + "/manifest.csv", "split", "no " + o->split + " assemblies");
            const std::vector<bool> feasible = samples::feasible_labels(loaded);
            if (std::count(feasible.begin(), feasible.end(), true) == 0 || std::count(feasible.begin(), feasible.end(), false) == 0) {
              throw common::InputError(o->data + "/manifest.csv", "split",
                                       "the " + o->split + " split holds " + (feasible.front() ? "feasible" : "infeasible") +
                                           " designs only: the ablation and the similarities compare the two classes");
            }
            const Eigen::MatrixXd x = model.embed(samples::graphs_of(loaded));
            const flow::FlowScores s = model.flow.score(x);
            if (!s.log_q.allFinite()) throw std::runtime_error("non-finite log q in the split");
            auto v = [](const Eigen::VectorXd& e) { return std::vector<double>(e.data(), e.data() + e.size()); };
            const auto ablation = analysis::likelihood_ablation(v(s.log_q), v(s.base), v(s.log_det), feasible);
            nlohmann::json ids = nlohmann::json::array();
            for (const auto& a : loaded) ids.push_back({{"id", a.row.id}, {"n_parts", a.row.n_parts}, {"feasible", a.row.feasible == "true"}});
            spdlog::info("t-SNE of {} points in input and latent space", loaded.size());
            const Eigen::MatrixXd map_input = analysis::tsne(x, o->tsne), map_latent = analysis::tsne(s.latent, o->tsne);
            auto points = [](const Eigen::MatrixXd& m) {
              nlohmann::json out = nlohmann::json::array();
              for (Eigen::Index r = 0; r < m.rows(); ++r) out.push_back({m(r, 0), m(r, 1)});
              return out;
            };
            const int k = std::min<int>(10, static_cast<int>(loaded.size() - 1) / 2);
            const nlohmann::json tsne = {{"assemblies", ids}, {"perplexity", o->tsne.perplexity}, {"seed", o->tsne.seed},
                                         {"input", {{"points", points(map_input)}, {"trustworthiness_k10", k >= 1 ? analysis::trustworthiness(x, map_input, k) : 0.0}}},
                                         {"latent", {{"points", points(map_latent)}, {"trustworthiness_k10", k >= 1 ? analysis::trustworthiness(s.latent, map_latent, k) : 0.0}}}};
            const auto sim_input = analysis::cosine_similarity(x, feasible), sim_latent = analysis::cosine_similarity(s.latent, feasible);
            common::write_file_atomically(out / "ablation.json",
                                          common::with_schema("ablation", {{"assemblies", ids}, {"log_q", v(s.log_q)}, {"base", v(s.base)},
                                                                           {"log_det", v(s.log_det)},
                                                                           {"delta", scorer->score_kind() == analysis::ScoreKind::log_q ? nlohmann::json(model.delta) : nlohmann::json()},
                                                                           {"terms", analysis::to_json(ablation)}})
                                                  .dump(2) + "\n");
            common::write_file_atomically(out / "tsne.json", common::with_schema("tsne", tsne).dump(2) + "\n");
            common::write_file_atomically(out / "similarity.json", common::with_schema("similarity", {{"input", analysis::to_json(sim_input, true)},
                                                                                                    {"latent", analysis::to_json(sim_latent, true)}})
                                                                       .dump() + "\n");
            staged.commit();
            for (const auto& a : ablation) {
              using common::readable_number;
              std::cout << fmt::format("{:<8} feasible {:>9} ± {:>6}   infeasible {:>9} ± {:>6}   overlap {:.2f}   AUROC {:.3f}\n", a.term,
                                       readable_number(a.feasible.mean), readable_number(a.feasible.std_dev), readable_number(a.infeasible.mean),
                                       readable_number(a.infeasible.std_dev), a.overlap, a.auroc);
            }
            std::cout << fmt::format("cosine similarity, input:  within feasible {:.3f}, within infeasible {:.3f}, between {:.3f}\n",
                                     sim_input.within_feasible, sim_input.within_infeasible, sim_input.between);
            std::cout << fmt::format("cosine similarity, latent: within feasible {:.3f}, within infeasible {:.3f}, between {:.3f}\n",
                                     sim_latent.within_feasible, sim_latent.within_infeasible, sim_latent.between);
            spdlog::info("wrote {}/ablation.json, tsne.json, similarity.json", o->out);
            return 0;
          }};
}

}  // namespace feasiflow::apps
