feasiflow_library(common
  SOURCES atomic_file.cpp column_standardiser.cpp early_stopping.cpp file_checksum.cpp folder_lock.cpp json_file.cpp limits.cpp output_schema.cpp part_types.cpp readable_number.cpp stage_log.cpp staged_folder.cpp
  HEADERS .
  PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE spdlog::spdlog)
add_subdirectory(distributed)
