#pragma once
// Loading a subject model in any format flypath reads (docs/own_model.md "Formats"): glTF
// 2.0 (.gltf, .glb; recognised by its content, whatever the file is called), OBJ with its MTL
// materials and textures (.obj), and PLY with vertex colours (.ply). All go through the same
// limits and URI sandbox (GltfLoadOptions) and report errors as "FILE: what is wrong".
#include <filesystem>
#include <glm/glm.hpp>
#include <optional>

#include "flypath/assets/gltf_loader.h"
#include "flypath/core/expected.h"
#include "flypath/core/mesh.h"

namespace flypath {

using ModelLoadOptions = GltfLoadOptions;

enum class ModelFormat { Gltf, Obj, Ply };

// The format of a file: glTF when it starts with "glTF" or "{", else by its extension (.obj,
// .ply, case-insensitive; .gltf and .glb are glTF). Nothing when it is none of them; a file
// that cannot be read is left to the loader to report.
std::optional<ModelFormat> modelFormatOf(const std::filesystem::path& file);

// Loads the model with the loader of its format (loadGltf for glTF), applies `placement`.
Expected<Model> loadModel(const std::filesystem::path& file, const ModelLoadOptions& options = {},
                          const glm::mat4& placement = glm::mat4(1.0f));

}  // namespace flypath
