cmake_minimum_required(VERSION 3.22)
# C is enabled because PCL's VTK dependency looks for MPI::MPI_C.
project(feasiflow VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Eigen before PCL (PCL's config otherwise fails on MPI::MPI_C).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree)
find_package(assimp REQUIRED)
find_package(fcl 0.7 REQUIRED)
find_package(TBB REQUIRED)
find_package(Torch REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core ml imgproc imgcodecs freetype)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(GTest REQUIRED)

add_compile_options(-Wall -Wextra)

# Each module folder is one library; dependencies point one way: geometry → graph → … → apps.
add_subdirectory(geometry)
add_subdirectory(graph)
add_subdirectory(flow)
add_subdirectory(samples)
add_subdirectory(analysis)
add_subdirectory(reports)
add_subdirectory(apps)
add_subdirectory(bench)

enable_testing()
add_subdirectory(tests)
