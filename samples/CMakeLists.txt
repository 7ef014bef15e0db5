add_library(feasiflow_samples
  catalog/part_catalog.cpp
  generator/assembly_generator.cpp
  generator/dataset_generation.cpp
  generator/dataset_reading.cpp)
target_link_libraries(feasiflow_samples PUBLIC feasiflow_graph PRIVATE CGAL::CGAL TBB::tbb)
