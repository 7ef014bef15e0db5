# The CLI holds the commands that need no LibTorch; the others are a module it loads when one of
# them runs (apps/commands.h), so that graph, plan and import start in a tenth of a second.
add_library(feasiflow_model_commands MODULE
  model_commands.cpp
  command_analyse.cpp
  command_embed.cpp
  command_ensemble.cpp
  command_evaluate.cpp
  command_experiment.cpp
  command_explain.cpp
  command_fit_domain.cpp
  command_generate.cpp
  command_report.cpp
  command_score.cpp
  command_sequence.cpp
  command_train_flow.cpp
  command_train_grace.cpp
  design_names.cpp
  flow_options.cpp
  geometry_options.cpp
  mpi_world.cpp
  number_checks.cpp
  switch_option.cpp)
target_link_libraries(feasiflow_model_commands PRIVATE feasiflow::reports feasiflow::catalog feasiflow::distributed CLI11::CLI11 spdlog::spdlog)
if(FEASIFLOW_MPI)
  target_link_libraries(feasiflow_model_commands PRIVATE MPI::MPI_CXX)
  target_compile_definitions(feasiflow_model_commands PRIVATE FEASIFLOW_WITH_MPI)
endif()
install(TARGETS feasiflow_model_commands LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

add_executable(feasiflow
  feasiflow.cpp
  command_graph.cpp
  command_import_grace.cpp
  command_import_scene.cpp
  command_parts.cpp
  command_plan.cpp
  design_names.cpp
  geometry_options.cpp
  number_checks.cpp)
add_executable(feasiflow::feasiflow ALIAS feasiflow)
target_link_libraries(feasiflow PRIVATE feasiflow::planner feasiflow::dataset feasiflow::catalog CLI11::CLI11 spdlog::spdlog
                                        ${CMAKE_DL_LIBS})
# Where the module lies beside bin/ once installed (the build tree keeps it in lib/).
# What `--version` says of the build beside the version and commit.
if(FEASIFLOW_MPI)
  set(feasiflow_build_options "${CMAKE_BUILD_TYPE}, MPI on")
else()
  set(feasiflow_build_options "${CMAKE_BUILD_TYPE}, MPI off")
endif()
target_compile_definitions(feasiflow PRIVATE FEASIFLOW_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}" FEASIFLOW_VERSION="${PROJECT_VERSION}"
                                             FEASIFLOW_BUILD_OPTIONS="${feasiflow_build_options}")
# The commit `--version` names, written at every build (only when it changed, so nothing rebuilds).
add_custom_target(feasiflow_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/feasiflow_commit.h
          -P ${PROJECT_SOURCE_DIR}/cmake/write_version_header.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/feasiflow_commit.h)
add_dependencies(feasiflow feasiflow_version_header)
target_include_directories(feasiflow PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(feasiflow feasiflow_model_commands)
install(TARGETS feasiflow EXPORT feasiflowTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The commands are glue (options, messages, file names) over the libraries, which do the work at
# full optimisation: -O1 halves their compile time (CLI11 is header-only and heavy), with no
# difference a user can time.
target_compile_options(feasiflow PRIVATE $<$<CONFIG:Release>:-O1>)
target_compile_options(feasiflow_model_commands PRIVATE $<$<CONFIG:Release>:-O1>)
