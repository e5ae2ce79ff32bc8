# The PRM (the paper's Algorithm 1, deterministic and parallel), the criteria and baselines, and
# the playback spline. Sees scoring's types only: views are scored by a callback it is handed.
add_library(flypath_planner STATIC
  src/prm.cpp
  src/criteria.cpp
  src/spline.cpp
)
add_library(flypath::planner ALIAS flypath_planner)
target_include_directories(flypath_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flypath_planner
  PUBLIC flypath::core flypath::scoring
  PRIVATE flypath::warnings TBB::tbb)
