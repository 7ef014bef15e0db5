feasiflow_library(encoder
  SOURCES grace_embedding.cpp grace_model.cpp grace_network.cpp internal/caching_cpu_allocator.cpp
  HEADERS .
  PUBLIC feasiflow::graph ${TORCH_LIBRARIES}
  PRIVATE feasiflow::distributed)
# LibTorch's headers are the heaviest: precompiled once for the files that use them.
target_precompile_headers(feasiflow_encoder PRIVATE <torch/torch.h>)
set_source_files_properties(grace_embedding.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
