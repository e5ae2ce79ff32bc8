# The Embree scene, ray packets, shading and the procedural environment. Reads no files: the
# subject arrives as a Model (pipeline/scene_loader.h loads it through assets).
flypath_module(renderer
  SOURCES src/environment.cpp src/render_scene.cpp src/subject_hierarchy.cpp
          src/texture_filter.cpp
  PUBLIC flypath::core
  PRIVATE embree TBB::tbb)
# Shading calls sqrt and friends for every sample: without errno (which nothing here reads) they
# are single instructions instead of a call guarded by a branch. The results are the same.
target_compile_options(flypath_renderer PRIVATE -fno-math-errno)
