feasiflow_library(planner
  SOURCES assembly_planner.cpp general_cell_planner.cpp grasp_candidates.cpp insertion_directions.cpp robot_config.cpp
          static_equilibrium.cpp
  HEADERS .
  PUBLIC feasiflow::geometry
  PRIVATE fmt::fmt ${GLPK_LIBRARY})
target_include_directories(feasiflow_planner SYSTEM PRIVATE ${GLPK_INCLUDE_DIR})
