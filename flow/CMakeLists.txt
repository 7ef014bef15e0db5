add_library(feasiflow_flow
  flow_model.cpp
  fused_flow.cpp
  fused_training.cpp
  normalizing_flow.cpp)
target_include_directories(feasiflow_flow PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(feasiflow_flow PUBLIC feasiflow_geometry ${TORCH_LIBRARIES} PRIVATE TBB::tbb)
target_precompile_headers(feasiflow_flow PRIVATE <torch/torch.h>)
# The fused inference path is plain loops: vectorised for this machine (the build machine is the
# machine that runs it), with fast math so that exp and tanh vectorise too. It includes no Eigen or
# LibTorch header: their inline code depends on the vector width it is compiled for.
set_source_files_properties(fused_flow.cpp fused_training.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON
                                                      COMPILE_OPTIONS "-O3;-march=native;-ffast-math")
