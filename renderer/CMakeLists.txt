add_library(flypath_renderer STATIC
  src/camera.cpp
  src/mesh.cpp
  src/gltf_loader.cpp
  src/gltf_validate.cpp
  src/gltf_materials.cpp
  src/scene_file.cpp
  src/environment.cpp
  src/render_scene.cpp
  src/image_io.cpp
  src/atomic_file.cpp
)
add_library(flypath::renderer ALIAS flypath_renderer)
target_include_directories(flypath_renderer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(flypath_renderer
  PUBLIC glm::glm flypath::options
  PRIVATE flypath::warnings embree OpenImageIO::OpenImageIO TBB::tbb TinyGLTF::TinyGLTF
          nlohmann_json::nlohmann_json stb)
target_compile_definitions(flypath_renderer PRIVATE
  FLYPATH_SOURCE_SCENES_DIR="${FLYPATH_SOURCE_SCENES_DIR}"
  FLYPATH_INSTALL_SCENES_DIR="${FLYPATH_INSTALL_SCENES_DIR}")
target_include_directories(flypath_renderer PRIVATE /usr/include/stb)
set_target_properties(flypath_renderer PROPERTIES POSITION_INDEPENDENT_CODE ON)
