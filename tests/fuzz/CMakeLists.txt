# One fuzz harness per loader (docs/results/fuzzing.md). With FEASIFLOW_FUZZ (clang): libFuzzer
# executables, which scripts/fuzz runs. Otherwise: the same harness with fuzz_replay.cpp's main().
# Either way CTest runs each over its seed corpus (corpus/<name>/) and the inputs of its findings
# (regressions/<name>/), so that fixed findings stay fixed. IGNORE_LEAKS: for the harnesses on
# assimp's readers, which leak on many a malformed file (no finding of ours; see scripts/fuzz).
function(feasiflow_fuzz_harness name)
  cmake_parse_arguments(ARG "IGNORE_LEAKS" "" "LIBRARIES" ${ARGN})
  set(target fuzz_${name})
  set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  if(FEASIFLOW_FUZZ)
    add_executable(${target} ${target}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    list(APPEND inputs -runs=0)  # run the inputs given, no fuzzing
  else()
    add_executable(${target} ${target}.cpp fuzz_replay.cpp)
  endif()
  target_link_libraries(${target} PRIVATE ${ARG_LIBRARIES})
  target_compile_definitions(${target} PRIVATE FEASIFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME Fuzz.${name} COMMAND ${target} ${inputs})
  set_tests_properties(Fuzz.${name} PROPERTIES TIMEOUT 300)
  if(ARG_IGNORE_LEAKS)
    set_tests_properties(Fuzz.${name} PROPERTIES ENVIRONMENT ASAN_OPTIONS=detect_leaks=0)
  endif()
endfunction()

feasiflow_fuzz_harness(json_file LIBRARIES feasiflow::common)
feasiflow_fuzz_harness(assembly_json LIBRARIES feasiflow::geometry)
feasiflow_fuzz_harness(load_mesh IGNORE_LEAKS LIBRARIES feasiflow::geometry)
feasiflow_fuzz_harness(import_scene IGNORE_LEAKS LIBRARIES feasiflow::geometry)
feasiflow_fuzz_harness(robot_config LIBRARIES feasiflow::planner)
feasiflow_fuzz_harness(grace_import LIBRARIES feasiflow::dataset)
feasiflow_fuzz_harness(manifest LIBRARIES feasiflow::dataset)
feasiflow_fuzz_harness(model_json LIBRARIES feasiflow::analysis)
feasiflow_fuzz_harness(near_miss_ratio LIBRARIES feasiflow::analysis)
feasiflow_fuzz_harness(part_catalog IGNORE_LEAKS LIBRARIES feasiflow::generator)
feasiflow_fuzz_harness(match_catalog_types IGNORE_LEAKS LIBRARIES feasiflow::geometry)
