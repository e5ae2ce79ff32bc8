# Scores of a rendered view (rule of thirds, camera-facing normals) and the overlay that draws
# them. Works on image buffers; OpenCV stays private.
flypath_module(scoring
  SOURCES src/scores.cpp src/overlay.cpp
  PUBLIC flypath::core
  PRIVATE ${OpenCV_LIBS} TBB::tbb)
target_include_directories(flypath_scoring SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
