add_library(feasiflow_samples
  catalog/part_catalog.cpp)
target_link_libraries(feasiflow_samples PUBLIC feasiflow_geometry PRIVATE CGAL::CGAL)
