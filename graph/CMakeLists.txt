# The assembly graph and its features (no LibTorch), then its two users: the planner (no LibTorch)
# and the GRACE encoder.
feasiflow_library(graph
  SOURCES assembly_graph.cpp grace_features.cpp graph_output.cpp
  HEADERS .
  PUBLIC feasiflow::geometry)
add_subdirectory(planner)
add_subdirectory(encoder)
