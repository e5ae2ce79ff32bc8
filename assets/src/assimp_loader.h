#pragma once
// OBJ and PLY (read by flypath itself) and STL, FBX, COLLADA, 3DS and OFF (through Assimp),
// onto the Model the glTF loader builds. Private to the assets module; model_loader.h is the
// public entry.
#include <filesystem>
#include <glm/glm.hpp>

#include "flypath/assets/model_loader.h"

namespace flypath {

Expected<Model> loadAssimpModel(const std::filesystem::path& file, ModelFormat format,
                                const GltfLoadOptions& options, const glm::mat4& placement);

}  // namespace flypath
