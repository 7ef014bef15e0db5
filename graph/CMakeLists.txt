add_library(feasiflow_graph
  assembly_graph.cpp
  assembly_planner.cpp
  graph_output.cpp
  robot_config.cpp)
target_link_libraries(feasiflow_graph PUBLIC feasiflow_geometry)
