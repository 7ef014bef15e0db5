feasiflow_library(reports
  SOURCES colours.cpp image.cpp plots.cpp render.cpp report.cpp
  HEADERS .
  PUBLIC feasiflow::analysis
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_freetype fmt::fmt OSMesa GLU)
target_include_directories(feasiflow_reports SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
