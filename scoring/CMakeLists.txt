# Scores of a rendered view (rule of thirds, camera-facing normals) and the overlay that draws
# them. Works on image buffers; OpenCV stays private.
add_library(flypath_scoring STATIC
  src/scores.cpp
  src/overlay.cpp
)
add_library(flypath::scoring ALIAS flypath_scoring)
target_include_directories(flypath_scoring PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flypath_scoring
  PUBLIC flypath::core
  PRIVATE flypath::warnings flypath::assets ${OpenCV_LIBS} TBB::tbb)
target_include_directories(flypath_scoring SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
