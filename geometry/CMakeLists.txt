add_library(feasiflow_geometry
  assembly.cpp
  assembly_geometry.cpp
  grace_import.cpp
  json_file.cpp
  load_mesh.cpp
  planar_surface.cpp
  segment_planar_surfaces.cpp
  surface_contacts.cpp
  surface_distances.cpp
  swept_collision.cpp
  triangle_mesh.cpp)
target_include_directories(feasiflow_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(feasiflow_geometry SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(feasiflow_geometry
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE CGAL::CGAL assimp::assimp fcl ${PCL_COMMON_LIBRARIES} ${PCL_KDTREE_LIBRARIES})
target_compile_definitions(feasiflow_geometry PRIVATE ${PCL_DEFINITIONS})
