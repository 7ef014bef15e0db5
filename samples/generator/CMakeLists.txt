feasiflow_library(generator
  SOURCES assembly_generator.cpp catalog_check.cpp catalog_generator.cpp part_moves.cpp
  HEADERS .
  PUBLIC feasiflow::geometry
  PRIVATE feasiflow::catalog fmt::fmt)
