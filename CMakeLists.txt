cmake_minimum_required(VERSION 3.22)
# C is enabled because PCL's VTK dependency looks for MPI::MPI_C.
project(feasiflow VERSION 0.2.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(FEASIFLOW_NATIVE "Compile the fused flow kernels for this machine's CPU (-march=native -ffast-math); OFF gives a portable build" ON)
option(FEASIFLOW_WERROR "Treat compiler warnings as errors (CI builds with it)" OFF)
option(FEASIFLOW_TESTS "Build the tests" ON)
option(FEASIFLOW_BENCH "Build the benchmarks and studies" ON)
option(FEASIFLOW_MPI "Split the batch commands across the ranks of an mpirun launch (Open MPI); OFF: one process only" ON)
option(FEASIFLOW_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer (make sanitize)" OFF)
option(FEASIFLOW_FUZZ "Build the libFuzzer harnesses of tests/fuzz, everything sanitised as with FEASIFLOW_SANITIZE (clang only)" OFF)
# Shared libraries, so that an installed feasiflow carries its private dependencies (CGAL, PCL,
# assimp, FCL, OpenCV, OSMesa) inside itself and find_package(feasiflow) needs only the public ones.
option(BUILD_SHARED_LIBS "Build the feasiflow libraries as shared libraries" ON)

include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# Eigen before PCL (PCL's config otherwise fails on MPI::MPI_C).
# The kdtree component brings FLANN (FLANN::FLANN), whose k-d trees the surface distances use.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree)
find_package(assimp REQUIRED)
# minizip, assimp's zip reader: 3MF archives are checked with it before assimp reads them.
find_package(PkgConfig REQUIRED)
pkg_check_modules(minizip REQUIRED IMPORTED_TARGET minizip)
find_package(fcl 0.7 REQUIRED)
# GLPK, the LP solver of the general cell's equilibrium test (no CMake or pkg-config file in Debian).
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)
find_package(TBB REQUIRED)
find_package(Torch REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core ml imgproc imgcodecs freetype)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
if(FEASIFLOW_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

add_compile_options(-Wall -Wextra)
if(FEASIFLOW_WERROR)
  add_compile_options(-Werror)
endif()

if(FEASIFLOW_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FEASIFLOW_FUZZ needs clang's libFuzzer: configure with -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage feedback for libFuzzer in every library; the harness executables add -fsanitize=fuzzer.
  # Line tables, so that a finding's stack names the lines.
  add_compile_options(-fsanitize=fuzzer-no-link -gline-tables-only)
endif()
if(FEASIFLOW_SANITIZE OR FEASIFLOW_FUZZ)
  # Undefined behaviour stops the program like a memory error does, so that a test fails on it.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # Under AddressSanitizer Eigen stops trusting malloc's alignment and stores its own offset before
  # each block, while PCL, built without it, exports Eigen's allocation functions that use plain
  # malloc: a block from one freed or resized by the other reads before its start (AddressSanitizer
  # reported it in LogisticRegression::fit). glibc's malloc is 16-byte aligned, all this build needs.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

include(cmake/feasiflow_library.cmake)

# Each module folder is one library (feasiflow::<name>); dependencies point one way:
# common → geometry → graph (graph, planner, encoder) → flow → samples → analysis → reports → apps.
add_subdirectory(common)
add_subdirectory(geometry)
add_subdirectory(graph)
add_subdirectory(flow)
add_subdirectory(samples)
add_subdirectory(analysis)
add_subdirectory(reports)
add_subdirectory(apps)
if(FEASIFLOW_BENCH)
  add_subdirectory(bench)
endif()

include(cmake/feasiflow_install.cmake)

if(FEASIFLOW_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
