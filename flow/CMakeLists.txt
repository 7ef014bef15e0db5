feasiflow_library(flow
  SOURCES flow_model.cpp fused_flow.cpp fused_training.cpp normalizing_flow.cpp
  HEADERS .
  PUBLIC feasiflow::common Eigen3::Eigen ${TORCH_LIBRARIES}
  PRIVATE TBB::tbb feasiflow::distributed)
target_precompile_headers(feasiflow_flow PRIVATE <torch/torch.h>)
# The fused paths are plain loops that include no Eigen or LibTorch header (their inline code
# depends on the vector width it is compiled for). With FEASIFLOW_NATIVE they are vectorised for
# the build machine, with fast math so that exp and tanh vectorise too; without it they are
# portable (and slower).
set(fused_options -O3)
if(FEASIFLOW_NATIVE)
  list(APPEND fused_options -march=native -ffast-math)
endif()
set_source_files_properties(fused_flow.cpp fused_training.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON COMPILE_OPTIONS "${fused_options}")
