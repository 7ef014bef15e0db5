add_library(feasiflow_flow
  normalizing_flow.cpp)
target_include_directories(feasiflow_flow PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(feasiflow_flow PUBLIC ${TORCH_LIBRARIES})
