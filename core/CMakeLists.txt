# Small value types every module shares: camera configuration and pose, image buffers, meshes,
# Expected/Status, the settings structs and their enums, the seeded RNG, atomic file writes,
# SHA-256.
flypath_module(core
  SOURCES src/camera.cpp src/camera_track.cpp src/mesh.cpp src/image.cpp src/settings.cpp src/atomic_file.cpp
          src/sha256.cpp src/large_array.cpp src/texel.cpp src/tone_mapping.cpp
  PUBLIC glm::glm flypath::options)
