#include "analysis/experiment/table1_experiment.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "analysis/baselines/boosted_trees.h"
#include "analysis/baselines/deep_svdd.h"
#include "analysis/baselines/difficulty.h"
#include "analysis/model/gaussian_likelihood_ratio.h"
#include "analysis/baselines/isolation_forest.h"
#include "analysis/baselines/knn_distance.h"
#include "analysis/baselines/logistic_regression.h"
#include "analysis/model/mahalanobis_distance.h"
#include "analysis/model/score_ensemble.h"
#include "analysis/baselines/supervised_svm.h"
#include "analysis/model/ensemble_model.h"
#include "analysis/model/model_training.h"
#include "analysis/metrics/roc.h"
#include "analysis/metrics/threshold.h"
#include "common/input_error.h"
#include "samples/dataset/design_statistics.h"

namespace feasiflow::analysis {

namespace {

std::vector<double> as_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

DatasetSplits load_splits(const std::filesystem::path& data,
                          const std::function<void(const std::string&, std::size_t, std::size_t)>& progress) {
  DatasetSplits s;
  auto read = [&](const std::string& split, bool feasible_only) {
    auto out = samples::load_assemblies(data, split, feasible_only, [&](std::size_t done, std::size_t total) {
      if (progress) progress(split, done, total);
    });
    if (out.empty()) throw common::InputError((data / "manifest.csv").string(), "split", "no " + split + " assemblies");
    return out;
  };
  s.catalog = samples::dataset_catalog(data);
  s.train = read("train", true);
  s.val = read("val", false);
  s.test = read("test", false);
  s.robot = samples::dataset_robot(data);
  return s;
}

namespace {

// The rows a learned model must beat: the best single design statistic (chosen on val, no
// learning beyond that choice) and two supervised models on all statistics, which use the val
// labels and are marked as such.
void add_statistic_baselines(const Eigen::MatrixXd& val, const std::vector<bool>& val_labels, const Eigen::MatrixXd& test,
                             const common::PartCatalog& catalog, Evaluation& e) {
  const std::vector<std::string> names = samples::design_statistic_names(catalog);
  const ChosenStatistic chosen = choose_statistic(val, val_labels);
  const std::string& name = names[static_cast<std::size_t>(chosen.column)];
  e.classifiers.push_back({"Best single design statistic (" + name + ", chosen on val)", "best_statistic",
                           as_vector(chosen.sign * test.col(chosen.column)), std::nullopt,
                           {{"statistic", name}, {"higher_means_feasible", chosen.sign > 0}, {"val_auroc", chosen.val_auroc}},
                           as_vector(chosen.sign * val.col(chosen.column))});
  e.classifiers.push_back({"Logistic regression on design statistics (uses labels)", "statistics_logistic",
                           as_vector(LogisticRegression::fit(val, val_labels).probability(test)), std::nullopt,
                           {{"supervised", true}, {"trained_on", "val labels"}, {"features", names}}, {}});
  e.classifiers.push_back({"Boosted trees on design statistics (uses labels)", "statistics_boosted",
                           as_vector(BoostedTrees::fit(val, val_labels).log_odds(test)), std::nullopt,
                           {{"supervised", true}, {"trained_on", "val labels"}, {"features", names}}, {}});
}

// The one-class scores users compare a density against, on the first model's embeddings (fitted on
// the feasible train split and, for the likelihood ratio, its near-misses when measured; k and the
// shrinkage chosen on val like OC-SVM's ν and γ), and the supervised RBF SVM trained on the val
// labels: the labelled ceiling, marked as such.
void add_embedding_baselines(const Eigen::MatrixXd& train, const Eigen::MatrixXd& background, const Eigen::MatrixXd& val,
                             const std::vector<bool>& val_labels, const Eigen::MatrixXd& test, Evaluation& e) {
  const KnnDistance knn = KnnDistance::fit_on_val(train, val, val_labels);
  e.classifiers.push_back({"k-NN distance on GRACE embeddings", "knn_distance", as_vector(knn.score(test)), std::nullopt,
                           {{"k", knn.k()}, {"val_auroc", knn.val_auroc()}, {"inputs", "standardised on the train split"}},
                           as_vector(knn.score(val))});
  const MahalanobisDistance mahalanobis = MahalanobisDistance::fit_on_val(train, val, val_labels);
  e.classifiers.push_back({"Mahalanobis distance on GRACE embeddings", "mahalanobis", as_vector(mahalanobis.score(test)), std::nullopt,
                           {{"shrinkage", mahalanobis.shrinkage()}, {"val_auroc", mahalanobis.val_auroc()}}, as_vector(mahalanobis.score(val))});
  const IsolationForest forest = IsolationForest::fit(train);
  e.classifiers.push_back({"Isolation forest on GRACE embeddings", "isolation_forest", as_vector(forest.score(test)), std::nullopt,
                           {{"trees", IsolationForestOptions().trees}, {"subsample", IsolationForestOptions().subsample}},
                           as_vector(forest.score(val))});
  const DeepSvdd svdd = DeepSvdd::fit(train);
  e.classifiers.push_back({"Deep SVDD on GRACE embeddings", "deep_svdd", as_vector(svdd.score(test)), std::nullopt,
                           {{"hidden", DeepSvddOptions().hidden}, {"output", DeepSvddOptions().output}, {"epochs", DeepSvddOptions().epochs},
                            {"train_objective", svdd.train_objective()}, {"inputs", "standardised on the train split"}},
                           as_vector(svdd.score(val))});
  if (background.rows() >= 2) {
    const GaussianLikelihoodRatio ratio = GaussianLikelihoodRatio::fit_on_val(train, background, val, val_labels);
    e.classifiers.push_back({"Likelihood ratio, feasible vs near-miss designs (Gaussians on GRACE embeddings)", "near_miss_ratio",
                             as_vector(ratio.score(test)), std::nullopt,
                             {{"shrinkage", ratio.shrinkage()}, {"val_auroc", ratio.val_auroc()}, {"background_designs", background.rows()},
                              {"background", "each feasible train design with one part moved 5, 10 or 20 mm along x or y, kept where it "
                                             "holds together and no parts overlap; no planner label"}},
                             as_vector(ratio.score(val))});
  }
  e.classifiers.push_back({"RBF SVM on GRACE embeddings (uses labels)", "embedding_svm",
                           as_vector(SupervisedSvm::fit(val, val_labels).score(test)), std::nullopt,
                           {{"supervised", true}, {"trained_on", "val labels"}, {"C", 1.0}, {"gamma", "1/d"}}, {}});
}

}  // namespace

Evaluation evaluate_measurements(const std::vector<const FeasibilityModel*>& models, const DesignMeasurements& train,
                                 const DesignMeasurements& val, const DesignMeasurements& test, const common::PartCatalog& catalog,
                                 const OneClassSvmGrid& svm_grid) {
  if (models.empty()) throw std::invalid_argument("no models to evaluate");
  // The baselines fit on train and choose their settings by val AUROC: too small a data set is bad
  // input, not a fault of theirs.
  if (train.rows.size() < 2) {
    throw common::InputError("train split", "", std::to_string(train.rows.size()) + " feasible designs: the baselines need at least 2");
  }
  Evaluation e;
  const std::vector<bool> test_labels = samples::feasible_labels(test.rows), val_labels = samples::feasible_labels(val.rows);
  if (std::count(val_labels.begin(), val_labels.end(), true) == 0 || std::count(val_labels.begin(), val_labels.end(), false) == 0) {
    throw common::InputError("val split", "", "needs feasible and infeasible designs (the baselines choose their settings by val AUROC)");
  }
  if (test.rows.empty()) throw common::InputError("test split", "", "no designs to evaluate");
  if (val.model_scores.size() != models.size() || test.model_scores.size() != models.size()) {
    throw std::invalid_argument("evaluate_measurements: val and test must be measured in full with the models");
  }
  e.val_labels = val_labels;
  for (std::size_t i = 0; i < test.rows.size(); ++i) e.rows.push_back({test.rows[i].id, test.rows[i].n_parts, test_labels[i]});
  for (std::size_t k = 0; k < models.size(); ++k) {
    nlohmann::json config = models[k]->report;
    // A model scored by its near-miss ratio: its row's val AUROC is the ratio's, the flow's kept beside it.
    if (models[k]->near_miss_ratio) {
      config["flow_val_auroc"] = config.value("val_auroc", nlohmann::json());
      config["val_auroc"] = models[k]->near_miss_ratio->val_auroc();
    }
    // Models of one kind would share a row name and a column: the later ones are numbered
    // ("… (2)", nf_gaussian_2).
    const auto earlier = [&](std::string (FeasibilityScorer::*label_of)() const) {
      return std::count_if(models.begin(), models.begin() + static_cast<std::ptrdiff_t>(k),
                           [&](const FeasibilityModel* m) { return (m->*label_of)() == (models[k]->*label_of)(); });
    };
    std::string name = models[k]->classifier_name(), column = models[k]->classifier_column();
    if (const auto n = earlier(&FeasibilityScorer::classifier_name); n > 0) name += " (" + std::to_string(n + 1) + ")";
    if (const auto n = earlier(&FeasibilityScorer::classifier_column); n > 0) column += "_" + std::to_string(n + 1);
    e.classifiers.push_back({name, column, test.model_scores[k], models[k]->delta, config, val.model_scores[k]});
  }
  const OneClassSvm svm = OneClassSvm::fit_on_grid(train.embeddings, val.embeddings, val_labels, svm_grid);
  e.classifiers.push_back({"OC-SVM on GRACE embeddings", "oc_svm", as_vector(svm.score(test.embeddings)), 0.0,
                           {{"nu", svm.choice().nu}, {"gamma", svm.choice().gamma}, {"val_auroc", svm.choice().val_auroc},
                            {"kernel", "rbf"}, {"inputs", "standardised on the train split"}},
                           as_vector(svm.score(val.embeddings))});
  add_embedding_baselines(train.embeddings, train.background, val.embeddings, val_labels, test.embeddings, e);
  const graph::GraceModel& encoder = models.front()->encoder;
  e.classifiers.push_back({"GRACE sequencing, feasible-only training", "grace_sequencing", test.sequencing, encoder.threshold(),
                           {{"confidence_threshold", encoder.threshold()},
                            {"score", "smallest step probability of the most probable complete sequence, 0 if none"}},
                           val.sequencing});
  add_statistic_baselines(val.statistics, val_labels, test.statistics, catalog, e);
  return e;
}

void add_model_ensemble(Evaluation& e, std::size_t first_row, std::size_t model_rows) {
  if (model_rows < 2) throw std::invalid_argument("add_model_ensemble: an ensemble needs at least two model rows");
  if (first_row + model_rows > e.classifiers.size()) throw std::invalid_argument("add_model_ensemble: fewer classifiers than model rows");
  const auto n_val = static_cast<Eigen::Index>(e.val_labels.size()), n_test = static_cast<Eigen::Index>(e.rows.size());
  const auto m = static_cast<Eigen::Index>(model_rows);
  Eigen::MatrixXd val(n_val, m), test(n_test, m);
  std::vector<std::string> members;
  for (Eigen::Index k = 0; k < m; ++k) {
    const ClassifierScores& c = e.classifiers[first_row + static_cast<std::size_t>(k)];
    if (static_cast<Eigen::Index>(c.val_scores.size()) != n_val || static_cast<Eigen::Index>(c.scores.size()) != n_test) {
      throw std::invalid_argument("add_model_ensemble: " + c.name + " lacks its val or test scores");
    }
    val.col(k) = Eigen::Map<const Eigen::VectorXd>(c.val_scores.data(), n_val);
    test.col(k) = Eigen::Map<const Eigen::VectorXd>(c.scores.data(), n_test);
    members.push_back(c.column);
  }
  // A model that scores every val design alike is bad input, not a fault: the error names it.
  const ScoreEnsemble ensemble = ScoreEnsemble::fit(val, members);
  const std::vector<double> val_scores = as_vector(ensemble.score(val));
  const ThresholdChoice delta = youden_threshold(val_scores, e.val_labels);
  e.classifiers.insert(e.classifiers.begin() + static_cast<std::ptrdiff_t>(first_row + model_rows),
                       {fmt::format("Ensemble of the {} models above it (their scores standardised on val, averaged)", model_rows), "model_ensemble",
                        as_vector(ensemble.score(test)), delta.threshold,
                        {{"members", members}, {"val_mean", as_vector(ensemble.mean().transpose())},
                         {"val_std", as_vector(ensemble.std_dev().transpose())}, {"val_auroc", auroc(val_scores, e.val_labels)}},
                        val_scores});
}

Evaluation evaluate_classifiers(const std::vector<const FeasibilityModel*>& models, const DatasetSplits& splits,
                                const OneClassSvmGrid& svm_grid, int background_variants) {
  if (models.empty()) throw std::invalid_argument("no models to evaluate");
  return evaluate_measurements(models, measure_designs(models, splits.train, splits.robot, splits.catalog, false, background_variants, splits.geometry),
                               measure_designs(models, splits.val, splits.robot, splits.catalog, true),
                               measure_designs(models, splits.test, splits.robot, splits.catalog, true), splits.catalog, svm_grid);
}

Evaluation evaluate_scorer(const FeasibilityScorer& scorer, const DatasetSplits& splits) {
  const std::vector<const FeasibilityModel*> models = scorer.models();
  Evaluation e = evaluate_classifiers(models, splits);
  if (models.size() == 1) return e;
  const auto scores_of = [&](const std::vector<samples::LoadedAssembly>& designs) {
    std::vector<double> out;
    for (const FeasibilityScore& s : scorer.score(samples::graphs_of(designs), samples::ids_of(designs), DomainCheck::off)) out.push_back(s.score);
    return out;
  };
  const std::vector<double> val = scores_of(splits.val);
  e.classifiers.insert(e.classifiers.begin() + static_cast<std::ptrdiff_t>(models.size()),
                       {scorer.classifier_name(), scorer.classifier_column(), scores_of(splits.test), scorer.threshold(),
                        {{"score", scorer.score_name()}, {"val_auroc", auroc(val, e.val_labels)}}, val});
  return e;
}

Table1Options::Table1Options() : flow_training(feasibility_flow_training()), ratio_flow_training(feasibility_flow_training()) {
  dataset.counts = {6036, 2865};
  // The ratio models' flows as measured at the paper's size (docs/results/table1.md): the score is
  // the ratio, the flow gives log q and the domain.
  ratio_flow_training.epochs = 40;
  ratio_flow_training.learning_rate = 1e-4;
}

Table1Options Table1Options::small() {
  Table1Options o;
  o.preset = "small";
  o.dataset.counts = {300, 150};
  o.grace.epochs = 15;
  o.grace.patience = 5;
  o.flow.hidden = 94;
  o.flow_training.epochs = 40;
  o.flow_training.patience = 10;
  o.flow_training.learning_rate = 1e-4;  // few layers and few epochs: a larger step than the paper's
  o.gaussian_layers = {8, 16};
  o.resampled_layers = {4};
  o.ratio_layers = {4};
  o.ratio_flow_training = o.flow_training;
  o.svm_grid.nu = {0.05, 0.2};
  o.svm_grid.gamma_factor = {0.3, 1.0};
  return o;
}

Evaluation run_table1_experiment(const Table1Options& options, const std::filesystem::path& out,
                                 const std::function<void(const std::string&)>& log) {
  const auto start = std::chrono::steady_clock::now();
  nlohmann::json run = {{"preset", options.preset}, {"seed", options.dataset.seed}};
  log(fmt::format("generating the data set ({} designs) into {}", fmt::join(options.dataset.counts, " + "), (out / "data").string()));
  auto stage = std::chrono::steady_clock::now();
  const samples::DatasetSummary summary = samples::generate_dataset(options.dataset, out / "data");
  run["dataset_seconds"] = seconds_since(stage);
  for (const auto& p : summary.per_part_count) {
    run["dataset"][std::to_string(p.n_parts)] = {{"designs", p.designs}, {"feasible", p.feasible}, {"infeasible", p.infeasible},
                                                  {"unknown", p.unknown}};
  }
  log("the data set's difficulty report (difficulty.json)");
  write_difficulty_report(out / "data");
  log("reading the splits (geometry and graphs)");
  stage = std::chrono::steady_clock::now();
  const DatasetSplits splits = load_splits(out / "data");
  run["loading_seconds"] = seconds_since(stage);
  std::vector<graph::GraceTrainingAssembly> train, val;
  for (const auto& a : splits.train) train.push_back({a.row.id, a.graph, a.assembly.label->sequences});
  for (const auto& a : splits.val) {
    if (a.row.feasible == "true") val.push_back({a.row.id, a.graph, a.assembly.label->sequences});
  }
  if (options.grace_trainings < 1) throw std::invalid_argument("the Table 1 experiment needs at least one GRACE training");
  // Training k's folders: grace/ and near_miss_ratio/ for the first, grace_seed<s>/ and
  // near_miss_ratio_seed<s>/ for the others.
  const auto suffix = [&](int k) { return k == 0 ? std::string() : fmt::format("_seed{}", options.grace.seed + static_cast<std::uint64_t>(k)); };
  std::vector<std::filesystem::path> encoder_folders;
  for (int k = 0; k < options.grace_trainings; ++k) {
    graph::GraceTrainingOptions grace = options.grace;
    grace.part_types = splits.catalog.type_names();
    grace.seed = options.grace.seed + static_cast<std::uint64_t>(k);
    const std::string name = "grace" + suffix(k);
    encoder_folders.push_back(out / name);
    // A training finished by an earlier run of the same settings on this data set (data/ refuses
    // other options) is kept, as complete designs are; one that does not load is trained again (the
    // new one replaces the folder whole: weights and description of two trainings never pair up).
    if (std::filesystem::exists(out / name / "model.json")) {
      try {
        if (graph::GraceModel::load(out / name).trained_as(grace, train.size())) {
          log(fmt::format("keeping {}/: GRACE trained as asked (seed {})", name, grace.seed));
          continue;
        }
      } catch (const common::InputError& e) {
        log(fmt::format("training {}/ again: {}", name, e.what()));
      }
    }
    log(fmt::format("training GRACE on {} feasible assemblies (seed {}) into {}", splits.train.size(), grace.seed, name));
    stage = std::chrono::steady_clock::now();
    graph::GraceModel::train(train, val, grace).save(out / name);
    run[name + "_seconds"] = seconds_since(stage);
  }
  // The embedding asked for, whatever a kept training was saved with (it does not change weights).
  const auto load_encoder = [&](const std::filesystem::path& folder, graph::GraceEmbedding embedding) {
    graph::GraceModel e = graph::GraceModel::load(folder);
    e.set_embedding(embedding);
    return e;
  };
  const graph::GraceModel encoder = load_encoder(out / "grace", options.grace.embedding);

  const std::vector<graph::GraceGraph> train_graphs = samples::graphs_of(splits.train);
  const Eigen::MatrixXd train_embeddings = encoder.embed(train_graphs), val_embeddings = encoder.embed(samples::graphs_of(splits.val));
  const std::vector<bool> val_labels = samples::feasible_labels(splits.val);
  const auto log_candidate = [&](const LayerCandidate& c) { log("  " + to_string(c)); };
  // What every model records of the experiment's data set.
  const auto record = [&](nlohmann::json provenance) { return ModelRecord{model_catalog(splits.catalog), splits.robot, splits.geometry, std::move(provenance)}; };
  std::vector<FeasibilityModel> models;
  for (const flow::FlowBase base : {flow::FlowBase::gaussian, flow::FlowBase::resampled}) {
    const std::vector<int>& layers = base == flow::FlowBase::gaussian ? options.gaussian_layers : options.resampled_layers;
    if (layers.empty()) continue;
    log(fmt::format("training NF, {} base, layers {}", flow::to_string(base), fmt::join(layers, ",")));
    flow::FlowConfig config = options.flow;
    config.base = base;
    stage = std::chrono::steady_clock::now();
    FeasibilityModel m = fit_feasibility_model(load_encoder(out / "grace", options.grace.embedding), train_graphs, train_embeddings, val_embeddings,
                                               val_labels, {config, layers, options.flow_training, log_candidate},
                                               record({{"experiment", "table1"}, {"preset", options.preset}, {"data", "data/ of the experiment folder"}}));
    run["nf_" + flow::to_string(base) + "_seconds"] = seconds_since(stage);
    m.save(out / ("nf_" + flow::to_string(base)));
    models.push_back(std::move(m));
  }
  if (models.empty()) throw std::invalid_argument("no flow to train: both layer lists are empty");
  const std::size_t paper_models = models.size();
  std::vector<std::string> ratio_folders;  // the ratio models' folders, for their ensemble
  if (!options.ratio_layers.empty() && !options.ratio_embeddings.empty()) {
    // One ratio model per embedding and GRACE training: near_miss_ratio<suffix>/ on the first
    // embedding, near_miss_ratio_<embedding><suffix>/ on the others.
    std::vector<graph::GraceModel> encoders;
    std::vector<std::string> names;
    std::vector<std::size_t> trainings;
    for (std::size_t j = 0; j < options.ratio_embeddings.size(); ++j) {
      for (std::size_t k = 0; k < encoder_folders.size(); ++k) {
        encoders.push_back(load_encoder(encoder_folders[k], options.ratio_embeddings[j]));
        names.push_back("near_miss_ratio" + (j == 0 ? std::string() : "_" + graph::to_string(options.ratio_embeddings[j])) + suffix(static_cast<int>(k)));
        trainings.push_back(k);
      }
    }
    std::vector<const graph::GraceModel*> encoder_pointers;
    for (const auto& e : encoders) encoder_pointers.push_back(&e);
    std::vector<const geometry::Assembly*> designs;
    for (const auto& a : splits.train) designs.push_back(&a.assembly);
    log(fmt::format("embedding up to {} near-misses of each of the {} feasible train designs", kNearMissVariants, designs.size()));
    const std::vector<Eigen::MatrixXd> backgrounds =
        near_miss_embeddings(encoder_pointers, designs, kNearMissVariants, splits.robot.touch_tolerance_mm, splits.geometry);
    if (backgrounds.front().rows() < 2) {
      throw common::InputError((out / "data").string(), "train", "fewer than two near-miss designs could be made of its train designs");
    }
    for (std::size_t i = 0; i < encoders.size(); ++i) {
      const std::string encoder_name = encoder_folders[trainings[i]].filename().string(), embedding = graph::to_string(encoders[i].embedding());
      log(fmt::format("training {}: the near-miss ratio on {} ({} embeddings, layers {})", names[i], encoder_name, embedding,
                      fmt::join(options.ratio_layers, ",")));
      const Eigen::MatrixXd ratio_train = encoders[i].embed(train_graphs), ratio_val = encoders[i].embed(samples::graphs_of(splits.val));
      stage = std::chrono::steady_clock::now();
      FeasibilityModel m =
          fit_feasibility_model(std::move(encoders[i]), train_graphs, ratio_train, ratio_val, val_labels,
                                {options.flow, options.ratio_layers, options.ratio_flow_training, log_candidate},
                                record({{"experiment", "table1"}, {"preset", options.preset}, {"data", "data/ of the experiment folder"},
                                        {"encoder", encoder_name + "/ of the experiment folder"}}),
                                &backgrounds[i]);
      run[names[i] + "_seconds"] = seconds_since(stage);
      log(fmt::format("  the near-miss ratio: val AUROC {:.4f} (shrinkage {:g})", m.near_miss_ratio->val_auroc(), m.near_miss_ratio->shrinkage()));
      m.save(out / names[i]);
      ratio_folders.push_back(names[i]);
      models.push_back(std::move(m));
    }
  }
  log("evaluating on the test split");
  std::vector<const FeasibilityModel*> pointers;
  for (const auto& m : models) pointers.push_back(&m);
  Evaluation evaluation = evaluate_classifiers(pointers, splits, options.svm_grid);
  if (models.size() - paper_models >= 2) {
    try {
      add_model_ensemble(evaluation, paper_models, models.size() - paper_models);
      // The same ensemble as a model that score and explain take (ensemble/), fitted on the same
      // val designs; its members are the saved ratio models, read back.
      std::vector<FeasibilityModel> members;
      for (const std::string& folder : ratio_folders) members.push_back(FeasibilityModel::load(out / folder));
      EnsembleModel::fit(std::move(members), ratio_folders, samples::graphs_of(splits.val), samples::ids_of(splits.val), val_labels)
          .save(out / "ensemble");
    } catch (const common::InputError& e) {
      // A ratio model that scores every val design alike leaves the table without the ensemble's row.
      log(fmt::format("no ensemble row: {}", e.what()));
    }
  }
  run["total_seconds"] = seconds_since(start);
  write_evaluation(evaluation, run, out);
  return evaluation;
}

}  // namespace feasiflow::analysis
