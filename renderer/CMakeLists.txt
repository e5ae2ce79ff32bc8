# The Embree scene, ray packets, shading and the procedural environment. Reads no files: the
# subject arrives as a Model (pipeline/scene_loader.h loads it through assets).
flypath_module(renderer
  SOURCES src/environment.cpp src/render_scene.cpp src/subject_hierarchy.cpp
          src/texture_filter.cpp
  PUBLIC flypath::core
  PRIVATE embree TBB::tbb)
