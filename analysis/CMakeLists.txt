add_library(feasiflow_analysis
  roc.cpp)
target_include_directories(feasiflow_analysis PUBLIC ${PROJECT_SOURCE_DIR})
