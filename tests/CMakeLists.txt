include(GoogleTest)

# One test executable per module folder.
function(feasiflow_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main feasiflow_test_support)
  add_dependencies(${name} feasiflow)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

add_library(feasiflow_test_support support/test_support.cpp)
target_link_libraries(feasiflow_test_support PUBLIC feasiflow::geometry GTest::gtest
                                             PRIVATE assimp::assimp)
target_compile_definitions(feasiflow_test_support PRIVATE FEASIFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                          FEASIFLOW_CLI="$<TARGET_FILE:feasiflow>")

feasiflow_test(test_geometry
  geometry/test_assembly.cpp
  geometry/test_grace_import.cpp
  geometry/test_load_mesh.cpp
  geometry/test_planar_surfaces.cpp
  geometry/test_surface_contacts.cpp
  geometry/test_swept_collision.cpp)
target_link_libraries(test_geometry PRIVATE feasiflow::dataset feasiflow::catalog)
feasiflow_test(test_graph
  graph/test_assembly_graph.cpp
  graph/test_assembly_planner.cpp
  graph/test_grace.cpp)
target_link_libraries(test_graph PRIVATE feasiflow::planner feasiflow::encoder feasiflow::dataset feasiflow::catalog)
target_precompile_headers(test_graph PRIVATE <torch/torch.h>)
feasiflow_test(test_flow
  flow/test_flow_model.cpp
  flow/test_fused_training.cpp
  flow/test_normalizing_flow.cpp)
target_link_libraries(test_flow PRIVATE feasiflow::flow)
feasiflow_test(test_analysis
  analysis/test_evaluation.cpp
  analysis/test_flow_cli.cpp
  analysis/test_gradient_map.cpp
  analysis/test_roc.cpp
  analysis/test_threshold_svm.cpp
  analysis/test_tsne_similarity.cpp)
target_link_libraries(test_analysis PRIVATE feasiflow::analysis)
feasiflow_test(test_samples
  samples/test_part_catalog.cpp
  samples/test_cli.cpp
  samples/test_generator.cpp)
target_link_libraries(test_samples PRIVATE feasiflow::dataset feasiflow::catalog)
feasiflow_test(test_reports
  reports/test_reports.cpp)
target_link_libraries(test_reports PRIVATE feasiflow::reports)
