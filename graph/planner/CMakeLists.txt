feasiflow_library(planner
  SOURCES assembly_planner.cpp robot_config.cpp
  HEADERS .
  PUBLIC feasiflow::geometry
  PRIVATE fmt::fmt)
