add_executable(feasiflow
  feasiflow.cpp
  command_explain.cpp
  command_flow.cpp
  command_generate.cpp
  command_grace.cpp
  command_graph.cpp
  command_import_grace.cpp
  command_parts.cpp
  command_plan.cpp
  command_report.cpp)
target_link_libraries(feasiflow PRIVATE feasiflow_reports feasiflow_analysis feasiflow_graph feasiflow_samples CLI11::CLI11 spdlog::spdlog)
