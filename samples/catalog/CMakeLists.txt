feasiflow_library(catalog
  SOURCES part_catalog.cpp
  HEADERS .
  PUBLIC feasiflow::geometry
  PRIVATE CGAL::CGAL)
