# speed/: benchmarks that print how fast things run; cli/: scripts that time the CLI end to end on
# many designs. studies/: research programs that print what a method achieves on a data set
# (counterfactual rates, embedding probes, the difficulty of a data set's labels).
add_executable(bench_geometry speed/bench_geometry.cpp)
target_link_libraries(bench_geometry PRIVATE feasiflow::graph feasiflow::catalog)
target_compile_definitions(bench_geometry PRIVATE FEASIFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_dataset speed/bench_dataset.cpp)
target_link_libraries(bench_dataset PRIVATE feasiflow::dataset feasiflow::catalog feasiflow::analysis)

add_executable(bench_grace speed/bench_grace.cpp)
target_link_libraries(bench_grace PRIVATE feasiflow::dataset feasiflow::encoder)

add_executable(bench_flow speed/bench_flow.cpp)
target_link_libraries(bench_flow PRIVATE feasiflow::flow feasiflow::encoder)

add_executable(study_counterfactuals studies/study_counterfactuals.cpp)
target_link_libraries(study_counterfactuals PRIVATE feasiflow::analysis)
target_compile_definitions(study_counterfactuals PRIVATE FEASIFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(study_embedding_probe studies/study_embedding_probe.cpp)
target_link_libraries(study_embedding_probe PRIVATE feasiflow::analysis opencv_core opencv_ml)
target_include_directories(study_embedding_probe SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

add_executable(study_difficulty studies/study_difficulty.cpp)
target_link_libraries(study_difficulty PRIVATE feasiflow::analysis)

add_executable(bench_cad_geometry speed/bench_cad_geometry.cpp)
target_link_libraries(bench_cad_geometry PRIVATE feasiflow::graph feasiflow::planner)

if(FEASIFLOW_MPI)
  add_executable(bench_training_group speed/bench_training_group.cpp)
  target_link_libraries(bench_training_group PRIVATE feasiflow::distributed feasiflow::encoder MPI::MPI_CXX)
endif()

add_executable(study_background_ratio studies/study_background_ratio.cpp)
target_link_libraries(study_background_ratio PRIVATE feasiflow::analysis fmt::fmt)

add_executable(study_weight_precision studies/study_weight_precision.cpp)
target_link_libraries(study_weight_precision PRIVATE feasiflow::analysis fmt::fmt)

add_executable(study_local_contrast studies/study_local_contrast.cpp)
target_link_libraries(study_local_contrast PRIVATE feasiflow::analysis fmt::fmt TBB::tbb)
