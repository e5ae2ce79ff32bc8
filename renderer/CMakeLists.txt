# The Embree scene, ray packets, shading and the procedural environment. Reads no files: the
# subject arrives as a Model (pipeline/scene_loader.h loads it through assets).
add_library(flypath_renderer STATIC
  src/environment.cpp
  src/render_scene.cpp
)
add_library(flypath::renderer ALIAS flypath_renderer)
target_include_directories(flypath_renderer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(flypath_renderer
  PUBLIC flypath::core
  PRIVATE flypath::warnings embree TBB::tbb)
set_target_properties(flypath_renderer PROPERTIES POSITION_INDEPENDENT_CODE ON)
