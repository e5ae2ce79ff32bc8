# The objectives and criteria, the PRM (the paper's Algorithm 1, deterministic and parallel), the
# baselines, and the playback spline. Sees scoring's types only: views are scored by a callback
# it is handed.
flypath_module(planner
  SOURCES src/objectives.cpp src/prm.cpp src/plan.cpp src/spline.cpp
  PUBLIC flypath::core flypath::scoring
  PRIVATE TBB::tbb)
