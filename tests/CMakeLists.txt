include(GoogleTest)

# Seconds a test may take: the sanitisers make LibTorch's tests ten and more times slower.
if(FEASIFLOW_SANITIZE)
  set(test_timeout_s 3600)
else()
  set(test_timeout_s 300)
endif()

# One test executable per module; the folders mirror the source tree (tests/graph/planner tests
# graph/planner, tests/apps the CLI's commands).
function(feasiflow_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest_main feasiflow_test_support ${ARG_LIBRARIES})
  add_dependencies(${name} feasiflow)
  # The tests drive the libraries, built at full optimisation; their own code needs little, and -O1
  # halves its compile time.
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 600 PROPERTIES TIMEOUT ${test_timeout_s})
endfunction()

add_library(feasiflow_test_support support/test_support.cpp)
target_compile_options(feasiflow_test_support PRIVATE $<$<CONFIG:Release>:-O1>)
target_link_libraries(feasiflow_test_support PUBLIC feasiflow::geometry GTest::gtest PRIVATE assimp::assimp)
target_compile_definitions(feasiflow_test_support PRIVATE FEASIFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                          FEASIFLOW_CLI="$<TARGET_FILE:feasiflow>")

feasiflow_test(test_common SOURCES common/test_common.cpp common/test_stage_log.cpp LIBRARIES feasiflow::common spdlog::spdlog)
feasiflow_test(test_geometry
  SOURCES
    geometry/test_assembly.cpp
    geometry/test_assembly_checks.cpp
    geometry/test_cad_joints.cpp
    geometry/test_geometry_options_json.cpp
    geometry/test_import_scene.cpp
    geometry/test_load_mesh.cpp
    geometry/test_rigid_mesh_fit.cpp
    geometry/test_segment_surfaces.cpp
    geometry/test_surface_contacts.cpp
    geometry/test_swept_collision.cpp
  LIBRARIES feasiflow::geometry feasiflow::catalog)
feasiflow_test(test_graph SOURCES graph/test_assembly_graph.cpp LIBRARIES feasiflow::graph feasiflow::dataset feasiflow::catalog)
feasiflow_test(test_planner SOURCES graph/planner/test_assembly_planner.cpp graph/planner/test_general_cell.cpp graph/planner/test_real_assemblies_general.cpp
               graph/planner/test_real_parts.cpp
               LIBRARIES feasiflow::planner feasiflow::generator feasiflow::catalog)
feasiflow_test(test_encoder SOURCES graph/encoder/test_grace.cpp
               LIBRARIES feasiflow::encoder feasiflow::planner feasiflow::generator feasiflow::catalog)
target_precompile_headers(test_encoder PRIVATE <torch/torch.h>)
feasiflow_test(test_flow
  SOURCES flow/test_flow_model.cpp flow/test_fused_training.cpp flow/test_normalizing_flow.cpp
  LIBRARIES feasiflow::flow)
feasiflow_test(test_samples
  SOURCES
    samples/catalog/test_part_catalog.cpp
    samples/generator/test_generator.cpp
    samples/generator/test_catalog_generator.cpp
    samples/dataset/test_dataset_generation.cpp
    samples/dataset/test_dataset_reading.cpp
    samples/dataset/test_perturbed_designs.cpp
    samples/dataset/test_grace_import.cpp
  LIBRARIES feasiflow::dataset feasiflow::catalog)
feasiflow_test(test_analysis
  SOURCES
    analysis/baselines/test_embedding_baselines.cpp
    analysis/baselines/test_one_class_svm.cpp
    analysis/baselines/test_statistics_baselines.cpp
    analysis/discussion/test_tsne_similarity.cpp
    analysis/experiment/test_design_measurements.cpp
    analysis/experiment/test_model_ensemble.cpp
    analysis/explanations/test_counterfactual.cpp
    analysis/explanations/test_diagnosis.cpp
    analysis/explanations/test_gradient_map.cpp
    analysis/metrics/test_evaluation.cpp
    analysis/metrics/test_roc.cpp
    analysis/metrics/test_threshold.cpp
    analysis/model/test_feasibility_model.cpp
    analysis/model/test_feasibility_scorer.cpp
    analysis/model/test_model_domain.cpp
    analysis/model/test_near_miss_background.cpp
  LIBRARIES feasiflow::analysis feasiflow::catalog feasiflow::generator)
feasiflow_test(test_reports SOURCES reports/test_render_and_plots.cpp LIBRARIES feasiflow::reports)
feasiflow_test(test_apps
  SOURCES
    apps/test_cli.cpp
    apps/test_documented_commands.cpp
    apps/test_explain_command.cpp
    apps/test_flow_commands.cpp
    apps/test_generate_command.cpp
    apps/test_grace_commands.cpp
    apps/test_graph_command.cpp
    apps/test_import_grace_command.cpp
    apps/test_import_scene_command.cpp
    apps/test_output_schema.cpp
    apps/test_parts_command.cpp
    apps/test_plan_command.cpp
    apps/test_report_command.cpp
    apps/test_score_command.cpp
  LIBRARIES feasiflow::reports)
# The MPI tests (mpirun -n 2) where the build splits commands across ranks.
if(FEASIFLOW_MPI)
  target_compile_definitions(test_apps PRIVATE FEASIFLOW_WITH_MPI)
endif()

# The installed package: find_package(feasiflow) from an install prefix builds and runs the example.
add_test(NAME Packaging.InstallAndBuildTheExample
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/packaging/test_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(Packaging.InstallAndBuildTheExample PROPERTIES TIMEOUT 300)

# The fuzz harnesses: libFuzzer executables with FEASIFLOW_FUZZ, else replays of their kept inputs.
add_subdirectory(fuzz)
