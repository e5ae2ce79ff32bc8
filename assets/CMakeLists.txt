# Every file format flypath reads or writes: glTF in (validated), scene JSON, path.json,
# PNG/EXR. Third-party parsers stay private to this module.
add_library(flypath_assets STATIC
  src/gltf_loader.cpp
  src/gltf_validate.cpp
  src/gltf_materials.cpp
  src/scene_file.cpp
  src/path_file.cpp
  src/image_io.cpp
)
add_library(flypath::assets ALIAS flypath_assets)
target_include_directories(flypath_assets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(flypath_assets
  PUBLIC flypath::core
  PRIVATE flypath::warnings OpenImageIO::OpenImageIO TBB::tbb TinyGLTF::TinyGLTF
          nlohmann_json::nlohmann_json stb)
target_compile_definitions(flypath_assets PRIVATE
  FLYPATH_SOURCE_SCENES_DIR="${FLYPATH_SOURCE_SCENES_DIR}"
  FLYPATH_INSTALL_SCENES_DIR="${FLYPATH_INSTALL_SCENES_DIR}")
target_include_directories(flypath_assets PRIVATE /usr/include/stb)
set_target_properties(flypath_assets PROPERTIES POSITION_INDEPENDENT_CODE ON)
