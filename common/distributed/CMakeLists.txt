# Data-parallel training across the processes of a launch (c10d, Gloo): the one part of common that
# needs LibTorch, in its own library so that the rest of common stays free of it.
feasiflow_library(distributed
  SOURCES training_group.cpp
  HEADERS .
  PUBLIC ${TORCH_LIBRARIES}
  PRIVATE gloo)
