add_library(flypath_planner STATIC
  src/prm.cpp
  src/criteria.cpp
  src/spline.cpp
  src/path_file.cpp
  src/plan_scene.cpp
)
add_library(flypath::planner ALIAS flypath_planner)
target_include_directories(flypath_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flypath_planner
  PUBLIC flypath::renderer flypath::scoring
  PRIVATE flypath::warnings TBB::tbb nlohmann_json::nlohmann_json)
