feasiflow_library(common
  SOURCES atomic_file.cpp json_file.cpp
  HEADERS .
  PUBLIC nlohmann_json::nlohmann_json)
