#pragma once
// OBJ and its MTL material libraries read by flypath itself, into the scene Assimp's importer
// would have returned (assimp_import.h), so that the loader places meshes and reads textures as
// for every other format: positions less `shift` (their centre, taken off in double and
// returned), texture coordinates (v
// flipped, as Assimp gives them), normals, vertex colours (`v x y z r g b`), polygons as fans, a
// mesh per material, and materials' Kd, d (or Tr) and map_Kd. Private to the assets module.
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "assimp_import.h"
#include "file_sandbox.h"
#include "flypath/assets/gltf_loader.h"
#include "flypath/core/expected.h"

namespace flypath::obj {

// `stem` is the model file's name without its extension: when a library the file names cannot
// be read, "<stem>.mtl" is tried instead, as Assimp does.
Expected<assimp::ImportedScene> read(const std::vector<unsigned char>& bytes,
                                     const std::string& fileLabel, const std::string& stem,
                                     const files::Sandbox& sandbox, const GltfLoadOptions& options,
                                     glm::dvec3& shift);

}  // namespace flypath::obj
