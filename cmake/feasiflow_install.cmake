# cmake --install: the CLI, the libraries, their public headers, the shipped samples, and a CMake
# package so that another project can find_package(feasiflow) and link feasiflow::<module>.
include(CMakePackageConfigHelpers)
set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/feasiflow)
install(EXPORT feasiflowTargets NAMESPACE feasiflow:: DESTINATION ${config_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/feasiflowConfig.cmake.in ${PROJECT_BINARY_DIR}/feasiflowConfig.cmake
                              INSTALL_DESTINATION ${config_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/feasiflowConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/feasiflowConfig.cmake ${PROJECT_BINARY_DIR}/feasiflowConfigVersion.cmake DESTINATION ${config_dir})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/samples/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/feasiflow/samples)
