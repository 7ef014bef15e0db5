add_library(feasiflow_graph
  assembly_graph.cpp
  graph_output.cpp)
target_link_libraries(feasiflow_graph PUBLIC feasiflow_geometry)
