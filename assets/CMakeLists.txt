# Every file format flypath reads or writes: glTF (validated; Draco and meshopt decoded), OBJ,
# PLY, STL, FBX, COLLADA, 3DS and OFF in (through Assimp), point clouds (PLY, OBJ, XYZ/PTS, LAS), WebP and AVIF textures, scene JSON,
# path.json, PNG/EXR.
# Third-party parsers stay private to this module.
# Written too: the camera animation as glTF, and a frame folder's manifest.
flypath_module(assets
  SOURCES src/gltf_loader.cpp src/gltf_validate.cpp src/gltf_materials.cpp src/gltf_schema.cpp
          src/gltf_compression.cpp src/gltf_instancing.cpp src/mesh_placement.cpp src/file_sandbox.cpp
          src/model_loader.cpp src/model_format.cpp src/assimp_loader.cpp src/assimp_import.cpp
          src/collada_check.cpp src/obj_reader.cpp src/polygon_triangulation.cpp
          src/isolated_process.cpp src/ply_scan.cpp src/scene_file.cpp
          src/path_file.cpp src/settings_schema.cpp src/image_io.cpp
          src/gltf_camera.cpp src/frame_manifest.cpp src/texture_codecs.cpp
          src/point_cloud.cpp src/point_text.cpp src/las_reader.cpp
  PUBLIC flypath::core
  PRIVATE OpenImageIO::OpenImageIO TBB::tbb TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json fmt::fmt stb
          draco::draco meshoptimizer::meshoptimizer assimp::assimp PkgConfig::webp PkgConfig::avif
          nanoflann)
target_compile_definitions(flypath_assets PRIVATE
  FLYPATH_SOURCE_SCENES_DIR="${FLYPATH_SOURCE_SCENES_DIR}"
  FLYPATH_INSTALL_SCENES_DIR="${FLYPATH_INSTALL_SCENES_DIR}")
target_include_directories(flypath_assets PRIVATE /usr/include/stb)
