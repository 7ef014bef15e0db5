# A program outside feasiflow's build that uses an installed feasiflow:
#   cmake -S examples/score_design -B build-example -DCMAKE_PREFIX_PATH=<install prefix>
#   cmake --build build-example && build-example/score_design MODEL ASSEMBLY...
cmake_minimum_required(VERSION 3.22)
project(score_design LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(feasiflow REQUIRED)

add_executable(score_design score_design.cpp)
target_link_libraries(score_design PRIVATE feasiflow::analysis)
