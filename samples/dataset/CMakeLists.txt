feasiflow_library(dataset
  SOURCES dataset_generation.cpp dataset_reading.cpp design_statistics.cpp grace_import.cpp perturbed_designs.cpp
  HEADERS .
  PUBLIC feasiflow::generator feasiflow::planner feasiflow::graph
  PRIVATE feasiflow::catalog TBB::tbb)
