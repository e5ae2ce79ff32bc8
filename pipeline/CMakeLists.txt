# The glue between the renderer and the planner: a scene file made into a RenderScene, views
# rendered and scored for the planner (ViewEvaluator), planScene and its playback check.
add_library(flypath_pipeline STATIC
  src/scene_loader.cpp
  src/evaluate.cpp
  src/plan_scene.cpp
)
add_library(flypath::pipeline ALIAS flypath_pipeline)
target_include_directories(flypath_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flypath_pipeline
  PUBLIC flypath::core flypath::assets flypath::renderer flypath::scoring flypath::planner
  PRIVATE flypath::warnings TBB::tbb)
