feasiflow_library(geometry
  SOURCES
    assembly.cpp
    assembly_checks.cpp
    assembly_geometry.cpp
    convex_hull.cpp
    geometry_options_json.cpp
    import_scene.cpp
    internal/face_adjacency.cpp
    internal/file_bytes.cpp
    internal/gltf_file.cpp
    internal/planar_regions.cpp
    load_mesh.cpp
    match_catalog_types.cpp
    rigid_mesh_fit.cpp
    surface.cpp
    segment_surfaces.cpp
    surface_contacts.cpp
    surface_distances.cpp
    swept_collision.cpp
    triangle_mesh.cpp
    write_obj.cpp
  HEADERS .
  PUBLIC feasiflow::common Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE CGAL::CGAL assimp::assimp PkgConfig::minizip fcl ${PCL_COMMON_LIBRARIES} FLANN::FLANN)
target_include_directories(feasiflow_geometry SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(feasiflow_geometry PRIVATE ${PCL_DEFINITIONS})
