# The Embree scene, ray packets, shading and the procedural environment. Reads no files: the
# subject arrives as a Model (pipeline/scene_loader.h loads it through assets).
flypath_module(renderer
  SOURCES src/adaptive_sampling.cpp src/alpha_coverage.cpp src/embree_scene.cpp src/environment.cpp
          src/environment_studio.cpp src/environment_underwater.cpp src/render_scene.cpp
          src/sample_pattern.cpp src/seafloor_patterns.cpp src/subject_hierarchy.cpp
          src/surfaces.cpp src/texture_filter.cpp src/tile_loop.cpp
  PUBLIC flypath::core
  PRIVATE embree TBB::tbb)
# Shading calls sqrt and friends for every sample: without errno (which nothing here reads) they
# are single instructions instead of a call guarded by a branch. The results are the same.
target_compile_options(flypath_renderer PRIVATE -fno-math-errno)
# No a * b + c fused into one rounding, even where an instruction set has FMA: the AVX2 and the
# baseline builds of the shading functions (src/fast_math.h) give the same bits.
target_compile_options(flypath_renderer PRIVATE -ffp-contract=off)
