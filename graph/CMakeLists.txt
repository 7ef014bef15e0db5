add_library(feasiflow_graph
  assembly_graph.cpp
  assembly_planner.cpp
  grace_embedding.cpp
  grace_features.cpp
  grace_model.cpp
  grace_network.cpp
  graph_output.cpp
  robot_config.cpp)
target_link_libraries(feasiflow_graph PUBLIC feasiflow_geometry ${TORCH_LIBRARIES})
# LibTorch's headers are the heaviest: precompiled once, for the two files that use them.
target_precompile_headers(feasiflow_graph PRIVATE <torch/torch.h>)
foreach(light assembly_graph.cpp assembly_planner.cpp grace_embedding.cpp grace_features.cpp graph_output.cpp robot_config.cpp)
  set_source_files_properties(${light} PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
endforeach()
