# Small value types every module shares: camera configuration and pose, image buffers, meshes,
# Expected/Status, the settings structs and their enums, the seeded RNG, atomic file writes.
add_library(flypath_core STATIC
  src/camera.cpp
  src/mesh.cpp
  src/settings.cpp
  src/atomic_file.cpp
)
add_library(flypath::core ALIAS flypath_core)
target_include_directories(flypath_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flypath_core PUBLIC glm::glm flypath::options PRIVATE flypath::warnings)
set_target_properties(flypath_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
