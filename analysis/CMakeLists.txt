add_library(feasiflow_analysis
  cosine_similarity.cpp
  counterfactual.cpp
  diagnosis.cpp
  evaluation.cpp
  feasibility_model.cpp
  gradient_map.cpp
  likelihood_ablation.cpp
  one_class_svm.cpp
  roc.cpp
  table1_experiment.cpp
  threshold.cpp
  tsne.cpp)
target_include_directories(feasiflow_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(feasiflow_analysis PUBLIC feasiflow_flow feasiflow_graph feasiflow_samples
                                         PRIVATE opencv_core opencv_ml fmt::fmt)
target_include_directories(feasiflow_analysis PRIVATE ${OpenCV_INCLUDE_DIRS})
