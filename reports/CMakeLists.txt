add_library(feasiflow_reports
  colours.cpp
  image.cpp
  plots.cpp
  render.cpp
  report.cpp)
target_include_directories(feasiflow_reports PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(feasiflow_reports SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(feasiflow_reports PUBLIC feasiflow_analysis
                                        PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_freetype fmt::fmt OSMesa GLU)
