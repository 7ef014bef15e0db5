add_executable(feasiflow
  feasiflow.cpp
  command_explain.cpp
  command_flow.cpp
  command_generate.cpp
  command_grace.cpp
  command_graph.cpp
  command_import_grace.cpp
  command_import_scene.cpp
  command_parts.cpp
  command_plan.cpp
  command_report.cpp
  geometry_options.cpp)
add_executable(feasiflow::feasiflow ALIAS feasiflow)
target_link_libraries(feasiflow PRIVATE feasiflow::reports feasiflow::catalog CLI11::CLI11 spdlog::spdlog)
install(TARGETS feasiflow EXPORT feasiflowTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The commands are glue (options, messages, file names) over the libraries, which do the work at
# full optimisation: -O1 halves their compile time (CLI11 is header-only and heavy), with no
# difference a user can time.
target_compile_options(feasiflow PRIVATE $<$<CONFIG:Release>:-O1>)
