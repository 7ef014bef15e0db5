# feasiflow_library(<name> SOURCES <files...> [HEADERS <dirs...>] [PUBLIC <deps...>] [PRIVATE <deps...>])
#
# One module folder's library: target feasiflow_<name>, alias and exported name feasiflow::<name>.
# HEADERS: the folders (relative to the calling folder; "." for itself) whose .h files are the
# module's public headers, installed under include/feasiflow/<module path>/. Private headers live in
# an internal/ folder beside them and are never installed.
function(feasiflow_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;HEADERS;PUBLIC;PRIVATE" ${ARGN})
  set(target feasiflow_${name})
  add_library(${target} ${ARG_SOURCES})
  add_library(feasiflow::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/feasiflow>)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  file(RELATIVE_PATH module ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  foreach(dir IN LISTS ARG_HEADERS)
    file(GLOB headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.h)
    if(dir STREQUAL ".")
      set(destination ${CMAKE_INSTALL_INCLUDEDIR}/feasiflow/${module})
    else()
      set(destination ${CMAKE_INSTALL_INCLUDEDIR}/feasiflow/${module}/${dir})
    endif()
    install(FILES ${headers} DESTINATION ${destination})
  endforeach()
  install(TARGETS ${target} EXPORT feasiflowTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()
