# The glue between the renderer and the planner: a scene file made into a RenderScene, views
# rendered and scored for the planner (ViewEvaluator), planScene and its playback check, the
# playback of a path file, and the folder of frames many renders fill together.
flypath_module(pipeline
  SOURCES src/scene_loader.cpp src/evaluate.cpp src/plan_scene.cpp src/playback.cpp
          src/frame_folder.cpp
  PUBLIC flypath::core flypath::assets flypath::renderer flypath::scoring flypath::planner
  PRIVATE TBB::tbb fmt::fmt)
