# One library, one folder per job: the feasibility model, its metrics, the baselines, the Table 1
# experiment, the analyses of the paper's discussion, and the explanations of a design's score.
feasiflow_library(analysis
  SOURCES
    baselines/boosted_trees.cpp
    baselines/deep_svdd.cpp
    baselines/difficulty.cpp
    baselines/isolation_forest.cpp
    baselines/knn_distance.cpp
    baselines/logistic_regression.cpp
    baselines/one_class_svm.cpp
    baselines/supervised_svm.cpp
    discussion/cosine_similarity.cpp
    discussion/likelihood_ablation.cpp
    discussion/tsne.cpp
    experiment/design_measurements.cpp
    experiment/table1_experiment.cpp
    explanations/counterfactual.cpp
    explanations/diagnosis.cpp
    explanations/explain_design.cpp
    explanations/gradient_map.cpp
    metrics/evaluation.cpp
    metrics/roc.cpp
    metrics/threshold.cpp
    model/ensemble_model.cpp
    model/feasibility_model.cpp
    model/feasibility_score.cpp
    model/feasibility_scorer.cpp
    model/gaussian_likelihood_ratio.cpp
    model/mahalanobis_distance.cpp
    model/model_domain.cpp
    model/model_training.cpp
    model/near_miss_background.cpp
    model/score_ensemble.cpp
  HEADERS baselines discussion experiment explanations metrics model
  PUBLIC feasiflow::flow feasiflow::encoder feasiflow::planner feasiflow::dataset
  PRIVATE opencv_core opencv_ml fmt::fmt)
target_include_directories(feasiflow_analysis SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
